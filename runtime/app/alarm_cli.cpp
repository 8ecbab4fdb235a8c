#include "runtime/app/alarm_cli.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "adapters/replay/sample_log_format.h"
#include "runtime/app/cli.h"
#include "runtime/duration.h"

namespace fovea::runtime::app {

namespace {

// Hands on the rows whose time `keep` accepts.
class KeptRows final : public alarms::JournalListener {
  public:
    KeptRows(JournalFile::KeepTime keep, alarms::JournalListener& to)
        : keep_(std::move(keep)), to_(to) {}
    void on_journal(const alarms::JournalEntry& entry) override {
        if (keep_(entry.t_ns)) to_.on_journal(entry);
    }

  private:
    JournalFile::KeepTime keep_;
    alarms::JournalListener& to_;
};

}  // namespace

models::Expected<std::unique_ptr<JournalFile>, models::Diagnostic> JournalFile::open(
    runtime::Session& session, const std::string& path, KeepTime keep) {
    std::unique_ptr<JournalFile> j(new JournalFile);
    j->file_ = path == "-" ? stdout : std::fopen(path.c_str(), "wb");
    if (!j->file_)
        return models::unexpected(models::Diagnostic{
            .message = fmt::format("cannot write '{}': {}", path, std::strerror(errno))});
    j->attach(session, std::move(keep));
    return j;
}

models::Expected<std::unique_ptr<JournalFile>, models::Diagnostic> JournalFile::in_memory(
    runtime::Session& session, KeepTime keep) {
    std::unique_ptr<JournalFile> j(new JournalFile);
    j->file_ = open_memstream(&j->memory_, &j->memory_size_);
    if (!j->file_)
        return models::unexpected(
            models::Diagnostic{.message = "no memory for the journal to check"});
    j->attach(session, std::move(keep));
    return j;
}

void JournalFile::attach(runtime::Session& session, KeepTime keep) {
    writer_ = std::make_unique<alarms::JournalCsvWriter>(session.alarms().rules(),
                                                         session.registry(), file_);
    if (keep) {
        kept_rows_ = std::make_unique<KeptRows>(std::move(keep), *writer_);
        session.alarms().add_listener(*kept_rows_);
    } else {
        session.alarms().add_listener(*writer_);
    }
}

JournalFile::~JournalFile() {
    if (writer_) writer_->flush();
    if (file_ && file_ != stdout) std::fclose(file_);
    std::free(memory_);
}

bool JournalFile::finish() {
    return writer_->flush() && std::fflush(file_) == 0;
}

std::string JournalFile::text() const {
    return memory_ ? std::string(memory_, memory_size_) : std::string();
}

namespace {

std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t begin = 0;
    while (begin < text.size()) {
        std::size_t end = text.find('\n', begin);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(begin, end - begin);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        lines.push_back(std::move(line));
        begin = end + 1;
    }
    return lines;
}

// A row's time (its first field, seconds with up to nine decimals) and its event: every
// field but the time and the value (journal.h's columns; quoted fields kept whole). A
// delay or a staleness check that runs out stamps the row with the signal's latest value,
// which on a live bus depends on which frame came first, so the value is left out too.
std::optional<std::pair<std::int64_t, std::string>> split_time(std::string_view row) {
    const std::size_t comma = row.find(',');
    if (comma == std::string_view::npos) return std::nullopt;
    const auto t = adapters::replay::parse_seconds(row.substr(0, comma));
    if (!t) return std::nullopt;
    constexpr std::size_t kValueField = 5;
    std::string event;
    std::size_t field = 1;
    bool quoted = false;
    for (const char c : row.substr(comma + 1)) {
        if (c == '"') quoted = !quoted;
        if (c == ',' && !quoted) ++field;
        if (field != kValueField) event += c;
    }
    return std::pair{*t, std::move(event)};
}

// Whether expected row i and given row j are the same event (alarm_cli.h).
class RowMatch {
  public:
    RowMatch(const std::vector<std::string>& expected, const std::vector<std::string>& given,
             std::int64_t tolerance_ns)
        : expected_(expected), given_(given), tolerance_ns_(tolerance_ns) {
        if (tolerance_ns_ <= 0) return;
        for (const auto& row : expected_) expected_times_.push_back(split_time(row));
        for (const auto& row : given_) given_times_.push_back(split_time(row));
        // Row 0 is the header; times count from each journal's first event.
        if (expected_times_.size() > 1 && expected_times_[1])
            expected_origin_ = expected_times_[1]->first;
        if (given_times_.size() > 1 && given_times_[1]) given_origin_ = given_times_[1]->first;
    }
    bool operator()(std::size_t i, std::size_t j) const {
        if (tolerance_ns_ <= 0 || i == 0 || j == 0) return expected_[i] == given_[j];
        const auto& e = expected_times_[i];
        const auto& g = given_times_[j];
        if (!e || !g || e->second != g->second) return false;
        const std::int64_t d = (g->first - given_origin_) - (e->first - expected_origin_);
        return (d < 0 ? -d : d) <= tolerance_ns_;
    }

  private:
    const std::vector<std::string>& expected_;
    const std::vector<std::string>& given_;
    std::int64_t tolerance_ns_;
    std::vector<std::optional<std::pair<std::int64_t, std::string>>> expected_times_, given_times_;
    std::int64_t expected_origin_ = 0, given_origin_ = 0;
};

}  // namespace

models::Expected<ExpectedJournal, models::Diagnostic> ExpectedJournal::read(
    const std::filesystem::path& path, std::int64_t tolerance_ns) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f)
        return models::unexpected(
            models::Diagnostic{.message = fmt::format("cannot read the expected journal '{}': {}",
                                                      path.string(), std::strerror(errno))});
    std::string text;
    char buffer[65536];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) text.append(buffer, n);
    const bool failed = std::ferror(f);
    std::fclose(f);
    if (failed)
        return models::unexpected(models::Diagnostic{
            .message = fmt::format("cannot read the expected journal '{}'", path.string())});
    ExpectedJournal e{path, split_lines(text), tolerance_ns};
    const std::string_view header = alarms::JournalCsvWriter::kHeader;
    if (e.lines.empty() || e.lines[0] != header.substr(0, header.size() - 1))
        return models::unexpected(models::Diagnostic{
            .file = path.string(),
            .line = 1,
            .message = fmt::format("not an alarm journal: the first line must be '{}'",
                                   header.substr(0, header.size() - 1))});
    for (std::size_t i = 1; tolerance_ns > 0 && i < e.lines.size(); ++i)
        if (!split_time(e.lines[i]))
            return models::unexpected(models::Diagnostic{
                .file = path.string(),
                .line = static_cast<int>(i + 1),
                .message = "with --tolerance every row must start with its time in seconds"});
    return e;
}

JournalDifferences ExpectedJournal::compare(const std::string& journal) const {
    const std::vector<std::string> got = split_lines(journal);
    const RowMatch match(lines, got, tolerance_ns);
    // Lines in both, aligned as a diff does (longest common subsequence), so one missing
    // event shows as one line, not as every line after it. Common ends are trimmed
    // first; a middle too large for the table is compared line by line.
    std::size_t head = 0, tail = 0;
    while (head < lines.size() && head < got.size() && match(head, head)) ++head;
    while (tail < lines.size() - head && tail < got.size() - head &&
           match(lines.size() - 1 - tail, got.size() - 1 - tail))
        ++tail;
    const std::size_t n = lines.size() - head - tail, m = got.size() - head - tail;
    enum class Op { Same, Expected, Given };
    std::vector<Op> ops;  // the middle, in order
    constexpr std::size_t kMaxCells = 4'000'000;
    if ((n + 1) * (m + 1) <= kMaxCells) {
        std::vector<std::uint16_t> lcs((n + 1) * (m + 1), 0);  // lcs[i][j]: of suffixes i, j
        auto at = [&](std::size_t i, std::size_t j) -> std::uint16_t& {
            return lcs[i * (m + 1) + j];
        };
        for (std::size_t i = n; i-- > 0;)
            for (std::size_t j = m; j-- > 0;)
                at(i, j) = match(head + i, head + j)
                               ? static_cast<std::uint16_t>(at(i + 1, j + 1) + 1)
                               : std::max(at(i + 1, j), at(i, j + 1));
        std::size_t i = 0, j = 0;
        while (i < n || j < m) {
            if (i < n && j < m && match(head + i, head + j))
                ops.push_back(Op::Same), ++i, ++j;
            else if (i < n && (j == m || at(i + 1, j) >= at(i, j + 1)))
                ops.push_back(Op::Expected), ++i;  // of a changed line, the expected one first
            else
                ops.push_back(Op::Given), ++j;
        }
    } else {
        for (std::size_t k = 0; k < std::max(n, m); ++k) {
            if (k < n && k < m && match(head + k, head + k)) {
                ops.push_back(Op::Same);
                continue;
            }
            if (k < n) ops.push_back(Op::Expected);
            if (k < m) ops.push_back(Op::Given);
        }
    }
    JournalDifferences result;
    std::string& out = result.report;
    // 0-based positions. What this run gave is placed at the first expected line of its
    // change, so a changed line shows as "expected" and "this run" at one line number.
    std::size_t differing = 0, line = head, given = head, change = head;
    bool in_change = false;
    constexpr std::size_t kShown = 20;  // lines printed, then a count
    for (Op op : ops) {
        if (op == Op::Same) {
            ++line, ++given;
            in_change = false;
            continue;
        }
        if (!in_change) change = line, in_change = true;
        if (++differing <= kShown)
            out +=
                op == Op::Expected
                    ? fmt::format("{}:{}: expected: {}\n", path.string(), line + 1, lines[line])
                    : fmt::format("{}:{}: this run: {}\n", path.string(), change + 1, got[given]);
        if (op == Op::Expected)
            ++line;
        else
            ++given;
    }
    if (differing > kShown) out += fmt::format("... and {} more\n", differing - kShown);
    if (differing)
        out += fmt::format("{} {}; {} events expected, {} given\n", differing,
                           differing == 1 ? "line differs" : "lines differ", lines.size() - 1,
                           got.empty() ? 0 : got.size() - 1);
    result.lines = differing;
    return result;
}

int check_journal(std::string_view command, const ExpectedJournal& expected, JournalFile& checked) {
    if (!checked.finish()) {
        fmt::print(stderr, "{}: no memory for the journal to check\n", command);
        return kInputError;
    }
    if (const JournalDifferences diff = expected.compare(checked.text()); diff.lines > 0) {
        fmt::print(stderr, "{}: the alarms differ from the expected journal\n{}", command,
                   diff.report);
        return kCheckFailed;
    }
    fmt::print(stderr, "{}: the alarms match {} ({} events)\n", command, expected.path.string(),
               expected.lines.size() - 1);
    return kOk;
}

void print_alarm_summary(runtime::Session& session) {
    // The engine thread has stopped: its state is ours to read.
    auto& engine = session.alarms();
    engine.publish();
    const auto s = engine.snapshot();
    const auto& rules = engine.rules();
    std::size_t not_normal = 0;
    for (std::size_t r = 0; r < rules.size(); ++r) {
        const auto& v = s->alarms[r];
        if (v.state == alarms::AlarmState::Normal && !v.active) continue;
        ++not_normal;
        const double age =
            v.activated_ns >= 0 ? static_cast<double>(s->t_ns - v.activated_ns) * 1e-9 : 0.0;
        fmt::print(stderr, "fovea: alarm '{}' ({}): {}{}{}{}\n", rules[r].name,
                   models::to_string(rules[r].priority), alarms::to_string(v.state),
                   v.active ? fmt::format(", active for {:.1f} s", age) : "",
                   v.questionable ? ", questionable" : "", v.first_out ? ", first-out" : "");
    }
    const auto& k = s->kpis;
    const std::string window =
        runtime::format_duration(session.project().alarm_settings.kpi_window_ns);
    fmt::print(
        stderr,
        "fovea: alarms: {} rules, {} not normal; {} annunciated ({:.1f} per {}, peak {} in {}); "
        "{} flood(s), {:.1f} s in flood; {} chattered; {} standing ({} long-standing)\n",
        rules.size(), not_normal, k.annunciated, k.average_per_window, window, k.peak_in_window,
        window, k.floods, static_cast<double>(k.time_in_flood_ns) * 1e-9, k.chattered, s->standing,
        s->long_standing);
    if (s->shelving_write_errors)
        fmt::print(stderr, "fovea: alarms: {} shelving file writes failed, last: {}\n",
                   s->shelving_write_errors, s->last_shelving_error);
}

}  // namespace fovea::runtime::app
