#include "runtime/report/html_report.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "runtime/duration.h"
#include "runtime/report/detail/svg.h"

namespace fovea::runtime::report {

namespace {

using alarms::JournalEvent;
using models::AlarmPriority;

// One activation of one alarm: from activation to clear (or the end of the data).
struct Episode {
    std::uint32_t rule;
    std::int64_t from_ns, to_ns;
    bool cleared = false;
    std::int64_t acknowledged_ns = -1;
};

std::vector<Episode> episodes(const ReportData& d, std::size_t rules) {
    std::vector<Episode> out;
    std::vector<std::int64_t> open(rules, -1);  // index into out
    for (const auto& e : d.journal) {
        if (e.rule >= rules) continue;
        std::int64_t& o = open[e.rule];
        if (e.event == JournalEvent::Activate && o < 0) {
            o = static_cast<std::int64_t>(out.size());
            out.push_back({e.rule, e.t_ns, d.end_ns});
        } else if (e.event == JournalEvent::Clear && o >= 0) {
            out[static_cast<std::size_t>(o)].to_ns = e.t_ns;
            out[static_cast<std::size_t>(o)].cleared = true;
            o = -1;
        } else if (e.event == JournalEvent::Acknowledge && o >= 0) {
            auto& ep = out[static_cast<std::size_t>(o)];
            if (ep.acknowledged_ns < 0) ep.acknowledged_ns = e.t_ns;
        }
    }
    return out;
}

// The most annunciations of one alarm within any chatter window (Activate and Realarm).
std::vector<std::uint32_t> chatter_peaks(const ReportData& d, std::size_t rules,
                                         std::int64_t window_ns) {
    std::vector<std::vector<std::int64_t>> times(rules);
    for (const auto& e : d.journal)
        if (e.rule < rules &&
            (e.event == JournalEvent::Activate || e.event == JournalEvent::Realarm))
            times[e.rule].push_back(e.t_ns);
    std::vector<std::uint32_t> peak(rules, 0);
    for (std::size_t r = 0; r < rules; ++r) {
        std::size_t lo = 0;
        for (std::size_t hi = 0; hi < times[r].size(); ++hi) {
            while (times[r][hi] - times[r][lo] >= window_ns) ++lo;
            peak[r] = std::max(peak[r], static_cast<std::uint32_t>(hi - lo + 1));
        }
    }
    return peak;
}

// A span of time as a clock shows it: "1:23.4" (m:ss.s) or "2:01:05" (h:mm:ss).
std::string clock(std::int64_t ns) {
    const std::int64_t tenths = ns / 100'000'000, s = tenths / 10;
    if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
    return fmt::format("{}:{:02}.{}", s / 60, s % 60, tenths % 10);
}

std::string priority_color(AlarmPriority p) {
    // The board's colours (instruments/style.cpp, ISA-101): red, orange, yellow.
    switch (p) {
        case AlarmPriority::Critical:
        case AlarmPriority::High:
            return "#e0322b";
        case AlarmPriority::Medium:
            return "#f08c00";
        case AlarmPriority::Low:
            return "#e6d200";
        case AlarmPriority::None:
            break;
    }
    return "#9a9ea4";
}

std::string percent(std::int64_t part, std::int64_t whole) {
    if (whole <= 0) return "-";
    return fmt::format("{:.1f} %", 100.0 * static_cast<double>(part) / static_cast<double>(whole));
}

class Writer {
  public:
    explicit Writer(const ReportInput& in)
        : in_(in),
          d_(*in.data),
          rules_(*in.rules),
          reg_(*in.registry),
          episodes_(episodes(d_, rules_.size())) {}

    std::string html() {
        out_ += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
        out_ +=
            fmt::format("<title>Fovea replay report: {}</title>\n", detail::escape(in_.project));
        out_ += kStyle;
        out_ += "</head><body>\n";
        summary();
        timeline();
        kpis();
        frequent();
        chattering();
        standing();
        traces();
        quality();
        source();
        out_ += "</body></html>\n";
        return std::move(out_);
    }

  private:
    static constexpr const char* kStyle =
        "<style>body{font-family:'DejaVu Sans',sans-serif;background:#1e2023;color:#c4c7cb;"
        "margin:24px;max-width:1100px}h1,h2{color:#e6e8ea;font-weight:normal}"
        "table{border-collapse:collapse;margin:8px 0}td,th{border-bottom:1px solid #3a3d41;"
        "padding:3px 10px;text-align:left}th{color:#868a90;font-weight:normal}"
        "td.n{text-align:right;font-variant-numeric:tabular-nums}.miss{color:#f08c00}"
        "svg{background:#2a2c2f;margin:4px 0}.trace{display:inline-block;margin:4px 12px 4px 0}"
        "p.note{color:#868a90}</style>\n";

    // Data time since the first sample.
    std::string at(std::int64_t t_ns) const {
        return clock(std::max<std::int64_t>(0, t_ns - d_.first_ns));
    }
    std::int64_t span() const { return std::max<std::int64_t>(1, d_.end_ns - d_.first_ns); }
    const std::string& rule_signal(std::uint32_t r) const {
        static const std::string none;
        const auto& ids = rules_[r].signal_ids;
        return ids.empty() ? none : reg_.info(ids.front()).name;
    }

    void summary() {
        out_ += fmt::format("<h1>Replay of {}</h1>\n<section id=\"summary\"><table>\n",
                            detail::escape(in_.project));
        std::string logs;
        for (const auto& l : in_.source.logs) logs += detail::escape(l) + "<br>";
        row("logs", logs);
        row("data time", d_.first_ns < 0 ? "no data" : at(d_.end_ns));
        row("signals", std::to_string(reg_.size()));
        row("alarm rules", std::to_string(rules_.size()));
        row("activations", std::to_string(episodes_.size()));
        out_ += "</table></section>\n";
    }

    void row(std::string_view key, const std::string& value) {
        out_ += fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", key, value);
    }

    void timeline() {
        out_ += "<section id=\"timeline\"><h2>Alarm timeline</h2>\n";
        if (rules_.empty() || d_.first_ns < 0) {
            out_ += "<p class=\"note\">No alarm rules or no data.</p></section>\n";
            return;
        }
        constexpr int kLabel = 230, kPlot = 820, kRow = 18;
        const int height = kRow * static_cast<int>(rules_.size()) + 24;
        detail::Svg svg(kLabel + kPlot + 10, height);
        auto x_of = [&](std::int64_t t) {
            return kLabel + kPlot * static_cast<double>(t - d_.first_ns) / span();
        };
        for (std::size_t r = 0; r < rules_.size(); ++r) {
            const double y = kRow * static_cast<double>(r);
            svg.text(4, y + 13, rules_[r].name, "#c4c7cb", 11);
            svg.line(kLabel, y + kRow, kLabel + kPlot, y + kRow, "#3a3d41", 1);
        }
        for (const Episode& e : episodes_) {
            const double y = kRow * static_cast<double>(e.rule) + 3;
            const double x0 = x_of(e.from_ns), x1 = std::max(x_of(e.to_ns), x0 + 2);
            svg.rect(x0, y, x1 - x0, kRow - 6, priority_color(rules_[e.rule].priority),
                     fmt::format("{}: {} to {}", rules_[e.rule].name, at(e.from_ns),
                                 e.cleared ? at(e.to_ns) : "the end"));
            if (e.acknowledged_ns >= 0)
                svg.line(x_of(e.acknowledged_ns), y, x_of(e.acknowledged_ns), y + kRow - 6,
                         "#e6e8ea", 1.5);
        }
        const double axis_y = kRow * static_cast<double>(rules_.size()) + 16;
        for (int k = 0; k <= 4; ++k) {
            const std::int64_t t = d_.first_ns + span() * k / 4;
            svg.text(x_of(t), axis_y, at(t), "#868a90", 10,
                     k == 0   ? detail::Anchor::Start
                     : k == 4 ? detail::Anchor::End
                              : detail::Anchor::Middle);
        }
        out_ += svg.str();
        out_ +=
            "<p class=\"note\">Bars: active (activation to clear), in the priority's colour; "
            "white ticks: acknowledged.</p></section>\n";
    }

    void kpis() {
        const auto& k = in_.kpis;
        const bool ten_minutes = in_.settings.kpi_window_ns == 600'000'000'000;
        const std::string window = runtime::format_duration(in_.settings.kpi_window_ns);
        out_ +=
            "<section id=\"kpis\"><h2>Alarm system performance (EEMUA 191, ISA-18.2)</h2>\n"
            "<table><tr><th>measure</th><th>this replay</th><th>target</th></tr>\n";
        auto kpi = [&](std::string_view what, const std::string& value, std::string_view target,
                       bool met) {
            out_ += fmt::format("<tr><td>{}</td><td class=\"n{}\">{}</td><td>{}</td></tr>\n", what,
                                met ? "" : " miss", value, target);
        };
        const double flood_share = static_cast<double>(k.time_in_flood_ns) / span();
        kpi(fmt::format("annunciations per {} (average)", window),
            fmt::format("{:.2f}", k.average_per_window),
            ten_minutes ? "about 1 (very likely acceptable), at most 2 (manageable)" : "-",
            !ten_minutes || k.average_per_window <= 2.0);
        kpi(fmt::format("annunciations in the busiest {}", window),
            std::to_string(k.peak_in_window), ten_minutes ? "at most 10" : "-",
            !ten_minutes || k.peak_in_window <= 10);
        kpi("floods",
            fmt::format("{} ({} in flood)", k.floods, percent(k.time_in_flood_ns, span())),
            "under 1 % of the time", flood_share < 0.01);
        kpi("alarms that chattered", std::to_string(k.chattered), "none", k.chattered == 0);
        kpi("annunciations in all", std::to_string(k.annunciated), "-", true);
        out_ += "</table></section>\n";
    }

    void frequent() {
        out_ += "<section id=\"frequent\"><h2>Most frequent alarms</h2>\n";
        std::vector<std::uint32_t> order;
        std::uint64_t total = 0;
        for (std::uint32_t r = 0; r < in_.annunciations.size() && r < rules_.size(); ++r)
            if (in_.annunciations[r] > 0) order.push_back(r), total += in_.annunciations[r];
        std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
            return in_.annunciations[a] > in_.annunciations[b];
        });
        if (order.size() > 10) order.resize(10);
        if (order.empty())
            out_ += "<p class=\"note\">No alarm was annunciated.</p>\n";
        else {
            out_ +=
                "<table><tr><th>alarm</th><th>signal</th><th>priority</th>"
                "<th>annunciations</th><th>share</th></tr>\n";
            for (std::uint32_t r : order)
                out_ += fmt::format(
                    "<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"n\">{}</td><td "
                    "class=\"n\">{}</td></tr>\n",
                    detail::escape(rules_[r].name), detail::escape(rule_signal(r)),
                    models::to_string(rules_[r].priority), in_.annunciations[r],
                    percent(static_cast<std::int64_t>(in_.annunciations[r]),
                            static_cast<std::int64_t>(total)));
            out_ += "</table>\n";
        }
        out_ += "</section>\n";
    }

    void chattering() {
        const auto peaks = chatter_peaks(d_, rules_.size(), in_.settings.chatter_window_ns);
        out_ += fmt::format(
            "<section id=\"chattering\"><h2>Chattering alarms</h2>\n<p class=\"note\">{} or more "
            "annunciations within {}.</p>\n",
            in_.settings.chatter_count, runtime::format_duration(in_.settings.chatter_window_ns));
        bool any = false;
        for (std::size_t r = 0; r < rules_.size(); ++r) {
            if (peaks[r] < static_cast<std::uint32_t>(in_.settings.chatter_count)) continue;
            if (!any) out_ += "<table><tr><th>alarm</th><th>most in one window</th></tr>\n";
            any = true;
            out_ += fmt::format("<tr><td>{}</td><td class=\"n\">{}</td></tr>\n",
                                detail::escape(rules_[r].name), peaks[r]);
        }
        out_ += any ? "</table>\n" : "<p>None.</p>\n";
        out_ += "</section>\n";
    }

    void standing() {
        out_ +=
            "<section id=\"standing\"><h2>Standing alarms</h2>\n<p class=\"note\">Active at "
            "the end of the replay, longest first.</p>\n";
        std::vector<const Episode*> open;
        for (const Episode& e : episodes_)
            if (!e.cleared) open.push_back(&e);
        std::stable_sort(open.begin(), open.end(), [](const Episode* a, const Episode* b) {
            return a->from_ns < b->from_ns;
        });
        if (open.empty())
            out_ += "<p>None.</p>\n";
        else {
            out_ += "<table><tr><th>alarm</th><th>active since</th><th>for</th><th></th></tr>\n";
            for (const Episode* e : open) {
                const std::int64_t age = d_.end_ns - e->from_ns;
                out_ += fmt::format(
                    "<tr><td>{}</td><td>{}</td><td class=\"n\">{}</td><td>{}</td></tr>\n",
                    detail::escape(rules_[e->rule].name), at(e->from_ns), clock(age),
                    age >= in_.settings.standing_after_ns ? "long-standing" : "");
            }
            out_ += "</table>\n";
        }
        out_ += "</section>\n";
    }

    void traces() {
        out_ += fmt::format(
            "<section id=\"traces\"><h2>Activations</h2>\n<p class=\"note\">The alarm's signal "
            "{} either side of each activation (the first {}); the vertical line is the "
            "activation, the dashed one the limit.</p>\n",
            runtime::format_duration(in_.trace_margin_ns), in_.max_traces);
        std::size_t shown = 0;
        for (const Episode& e : episodes_) {
            if (shown == in_.max_traces) break;
            const auto& ids = rules_[e.rule].signal_ids;
            if (ids.empty()) continue;
            ++shown;
            out_ += "<div class=\"trace\">";
            out_ += trace_svg(e, ids.front());
            out_ += "</div>\n";
        }
        if (shown == 0) out_ += "<p>None.</p>\n";
        out_ += "</section>\n";
    }

    std::string trace_svg(const Episode& e, models::SignalId id) const {
        constexpr int kW = 340, kH = 120, kPad = 4, kTop = 16;
        const Trace& tr = d_.traces[id];
        const std::int64_t t0 = e.from_ns - in_.trace_margin_ns,
                           t1 = e.from_ns + in_.trace_margin_ns;
        const auto lo = std::lower_bound(tr.t_ns.begin(), tr.t_ns.end(), t0) - tr.t_ns.begin();
        const auto hi = std::upper_bound(tr.t_ns.begin(), tr.t_ns.end(), t1) - tr.t_ns.begin();
        const alarms::Rule& rule = rules_[e.rule];
        const bool has_limit =
            rule.kind == alarms::AlarmKind::Hi || rule.kind == alarms::AlarmKind::HiHi ||
            rule.kind == alarms::AlarmKind::Lo || rule.kind == alarms::AlarmKind::LoLo;
        double vmin = has_limit ? rule.limit : INFINITY, vmax = has_limit ? rule.limit : -INFINITY;
        for (auto i = lo; i < hi; ++i)
            if (std::isfinite(tr.values[static_cast<std::size_t>(i)]))
                vmin = std::min(vmin, tr.values[static_cast<std::size_t>(i)]),
                vmax = std::max(vmax, tr.values[static_cast<std::size_t>(i)]);
        detail::Svg svg(kW, kH);
        svg.text(kPad, 12,
                 fmt::format("{} ({}) at {}", rule.name, reg_.info(id).name, at(e.from_ns)),
                 priority_color(rule.priority), 10);
        if (!(vmax >= vmin)) return svg.str();
        if (vmax == vmin) vmin -= 1, vmax += 1;
        const double pad = 0.08 * (vmax - vmin);
        vmin -= pad, vmax += pad;
        auto x_of = [&](std::int64_t t) {
            return kPad +
                   (kW - 2 * kPad) * static_cast<double>(t - t0) / static_cast<double>(t1 - t0);
        };
        auto y_of = [&](double v) {
            return kH - kPad - (kH - kPad - kTop) * (v - vmin) / (vmax - vmin);
        };
        std::vector<std::pair<double, double>> points;
        for (auto i = lo; i < hi; ++i) {
            const auto k = static_cast<std::size_t>(i);
            if (std::isfinite(tr.values[k]))
                points.emplace_back(x_of(tr.t_ns[k]), y_of(tr.values[k]));
        }
        if (has_limit)
            svg.line(kPad, y_of(rule.limit), kW - kPad, y_of(rule.limit), "#868a90", 1, true);
        svg.line(x_of(e.from_ns), kTop, x_of(e.from_ns), kH - kPad, priority_color(rule.priority),
                 1);
        svg.polyline(detail::thin_polyline(points), "#e6e8ea");
        svg.text(kW - 80, kH - 6, fmt::format("{:.4g} .. {:.4g}", vmin + pad, vmax - pad),
                 "#868a90", 9);
        return svg.str();
    }

    void quality() {
        out_ +=
            "<section id=\"quality\"><h2>Data quality</h2>\n<p class=\"note\">Share of the "
            "time since each signal was first heard; stale: no update within its expected "
            "period (also counted under its quality).</p>\n<table><tr><th>signal</th>"
            "<th>samples</th><th>good</th><th>uncertain</th><th>bad</th><th>stale</th></tr>\n";
        for (models::SignalId id = 0; id < reg_.size(); ++id) {
            const SignalTime& s = d_.signals[id];
            if (s.first_ns < 0) {
                out_ += fmt::format(
                    "<tr><td>{}</td><td class=\"n\">0</td><td colspan=\"4\" class=\"miss\">never "
                    "heard</td></tr>\n",
                    detail::escape(reg_.info(id).name));
                continue;
            }
            const std::int64_t heard = d_.end_ns - s.first_ns;
            out_ += fmt::format(
                "<tr><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td "
                "class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>\n",
                detail::escape(reg_.info(id).name), s.samples, percent(s.good_ns, heard),
                percent(s.uncertain_ns, heard), percent(s.bad_ns, heard),
                percent(s.stale_ns, heard));
        }
        out_ += "</table></section>\n";
    }

    void source() {
        const SourceCounts& c = in_.source;
        out_ += "<section id=\"source\"><h2>What the logs held</h2>\n<table>\n";
        auto count = [&](std::string_view what, std::uint64_t n) {
            out_ += fmt::format("<tr><th>{}</th><td class=\"n\">{}</td></tr>\n", what, n);
        };
        count("records read", c.frames);
        count("samples decoded", c.samples);
        count("frames with an ID no DBC knows", c.unknown_frames);
        count("frames on buses the project does not map", c.unmapped_frames);
        count("malformed lines or records", c.malformed);
        count("samples dropped as out of order", c.out_of_order);
        out_ += "</table></section>\n";
    }

    const ReportInput& in_;
    const ReportData& d_;
    const std::vector<alarms::Rule>& rules_;
    const models::SignalRegistry& reg_;
    std::vector<Episode> episodes_;
    std::string out_;
};

}  // namespace

std::string html_report(const ReportInput& in) {
    return Writer(in).html();
}

}  // namespace fovea::runtime::report
