#include "runtime/authoring/detail/dbc_notes.h"

#include <cmath>

#include <fmt/format.h>

namespace fovea::runtime::authoring::detail {

namespace can = adapters::can;

namespace {

std::string duration_text(std::int64_t ns) {
    if (ns >= 1'000'000'000) return fmt::format("{:g} s", static_cast<double>(ns) * 1e-9);
    if (ns >= 1'000'000) return fmt::format("{:g} ms", static_cast<double>(ns) * 1e-6);
    return fmt::format("{:g} us", static_cast<double>(ns) * 1e-3);
}

std::string id_text(std::uint32_t id, bool extended) {
    return extended ? fmt::format("0x{:08X}", id) : fmt::format("0x{:03X}", id);
}

std::string file_names(const std::vector<std::filesystem::path>& files) {
    std::vector<std::string> names;
    for (const auto& f : files) names.push_back(f.filename().string());
    return fmt::format("{}", fmt::join(names, ", "));
}

std::string header(const GeneratedProject& out, const LogSurvey* survey,
                   const DbcProjectRequest& request) {
    std::string text = fmt::format("Fovea project written by `fovea new` from {} ({} messages)",
                                   file_names(request.dbc), out.messages);
    if (survey)
        text += fmt::format("\nand {} ({} frames, {} of them of those messages)",
                            log_names(request.logs), survey->frames, survey->matched);
    const std::string self = request.file.filename().string();
    return text + fmt::format(
                      ".\nEdit anything: `fovea check {0}` validates it, `fovea open {0}` shows "
                      "it,\nand docs/project-file.md describes every key.",
                      self);
}

std::string group_note(const MessagePlan& plan, const can::DbcMessage& m, const LogSurvey* survey) {
    std::string text = fmt::format("{}: ID {}{}", m.name, id_text(m.id, m.extended),
                                   m.extended ? " (extended)" : "");
    if (!plan.node.empty()) text += fmt::format(", sent by {}", plan.node);
    const std::int64_t observed = survey ? survey->messages[plan.message].period_ns : 0;
    if (m.cycle_time_ns > 0)
        text += fmt::format(", every {} (its cycle time)", duration_text(m.cycle_time_ns));
    else if (observed > 0)
        text += fmt::format(", every {} (observed)", duration_text(observed));
    else if (survey)
        text += ", sent on events (no regular period observed)";
    if (survey)
        text += fmt::format("; {} frames in the log", survey->messages[plan.message].frames);
    if (!plan.bookkeeping.empty())
        text += fmt::format("\nnot on instruments (counters and checksums): {}",
                            fmt::join(plan.bookkeeping, ", "));
    if (!plan.switches.empty())
        text +=
            fmt::format("\nnot on instruments (multiplexor): {}", fmt::join(plan.switches, ", "));
    return text;
}

std::string canvas_note(Canvas::Kind canvas) {
    switch (canvas) {
        case Canvas::Kind::Board:
            return "A 2D board of its own: anchors [x, y] in its pixels, one per group, on a "
                   "grid by sending node.\nMove them where they belong; the board is framed to "
                   "the window.";
        case Canvas::Kind::Model:
            return "Anchors [x, y, z] on the top of the 3D model's bounding box, one per group, "
                   "on a grid\nby sending node: move each onto the part it measures.";
        case Canvas::Kind::Backdrop:
            return "Anchors [x, y] in the backdrop's pixels (origin top left), one per group, on "
                   "a grid\nby sending node over the whole picture: move each onto the part it "
                   "measures.";
    }
    return {};
}

}  // namespace

std::string log_names(const std::vector<std::filesystem::path>& logs) {
    return file_names(logs);
}

std::pair<double, double> observed_range(double min, double max) {
    if (max > min) return {min, max};
    if (min == 0.0) return {0.0, 1.0};
    return {std::min(0.0, min), std::max(0.0, min)};
}

std::string signal_note(const can::DbcSignal& signal, const Observation& seen, bool range_taken,
                        const std::string& logs) {
    std::vector<std::string> parts;
    if (range_taken)
        parts.push_back(
            fmt::format("values {:g} .. {:g} (the DBC gives no range)", seen.min, seen.max));
    if (seen.period_ns > 0)
        parts.push_back(
            fmt::format("every {} (the DBC gives no cycle time)", duration_text(seen.period_ns)));
    return fmt::format("{} in {}: {}", signal.name, logs, fmt::join(parts, "; "));
}

std::string stale_message(const std::string& message, std::int64_t period_ns, double factor) {
    return fmt::format("{} stopped: no frame for {:g} periods of {}", message, factor,
                       duration_text(period_ns));
}

std::string alarms_note(double stale_factor) {
    return fmt::format(
        "Stale alarms, priority low: a message that occurs in the log stopped for {:g} of its "
        "periods\n([project] stale_factor). Add limits on what matters: kind = \"hi\", "
        "limit = ..., see\ndocs/project-file.md, [[alarm]].",
        stale_factor);
}

models::Diagnostics no_match(const DbcProjectRequest& request, const LogSurvey& survey,
                             const std::vector<can::Database>& databases) {
    std::vector<std::string> seen, expected;
    for (const auto& [id, extended] : survey.unmatched) seen.push_back(id_text(id, extended));
    for (const auto& db : databases)
        for (const auto& m : db.messages)
            if (expected.size() < kUnmatchedKept) expected.push_back(id_text(m.id, m.extended));
    models::Diagnostics d;
    const std::string what = survey.frames == 0
                                 ? "hold no CAN frame"
                                 : fmt::format(
                                       "hold {} frames, none of them a message of {} (IDs in "
                                       "the logs: {}; the DBC's: {}, ...)",
                                       survey.frames, file_names(request.dbc),
                                       fmt::join(seen, ", "), fmt::join(expected, ", "));
    d.error(log_names(request.logs), 0, 0, fmt::format("the logs {}", what));
    return d;
}

models::Diagnostics nothing_to_show(const DbcProjectRequest& request, const GeneratedProject& out) {
    models::Diagnostics d;
    if (request.logs.empty())
        d.error(file_names(request.dbc), 0, 0,
                fmt::format("none of the {} messages has a signal to show (only counters, "
                            "checksums and multiplexor switches): no group to write",
                            out.messages));
    else
        d.error(log_names(request.logs), 0, 0,
                fmt::format("{} of the {} frames are messages of {}, but none of them decoded a "
                            "signal to show (frames shorter than the DBC says, or only counters "
                            "and checksums): no group to write",
                            out.log_matched, out.log_frames, file_names(request.dbc)));
    return d;
}

void annotate(GeneratedProject& out, const std::vector<MessagePlan>& plans,
              const can::Decoder& decoder, const LogSurvey* survey, Canvas::Kind canvas,
              bool interface_from_logs, const DbcProjectRequest& request) {
    out.comments.header = header(out, survey, request);
    std::string bus =
        "One CAN bus, listen-only: Fovea never transmits on it unless transmit = true.\n"
        "Signals take the DBC's names; a name two messages share becomes Message.Signal.";
    if (interface_from_logs)
        bus += fmt::format(
            "\nThe interface is the one the log names ({}); a live bus may be "
            "called otherwise.",
            out.project.buses.front().interface);
    out.comments.set("bus", 0, bus);
    for (std::size_t g = 0; g < plans.size(); ++g) {
        out.comments.set("group", g,
                         group_note(plans[g], decoder.message(plans[g].message), survey));
        if (g > 0 && plans[g].node == plans[g - 1].node) continue;
        std::size_t count = 0;
        for (std::size_t h = g; h < plans.size() && plans[h].node == plans[g].node; ++h) ++count;
        const std::string block = fmt::format(
            "{}: {} group{}", plans[g].node.empty() ? "no sending node" : "node " + plans[g].node,
            count, count == 1 ? "" : "s");
        out.comments.set("anchor", g, g == 0 ? canvas_note(canvas) + "\n\n" + block : block);
    }
}

}  // namespace fovea::runtime::authoring::detail
