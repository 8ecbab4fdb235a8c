#include "runtime/checkpoint_file.h"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include <fmt/format.h>
#include <boost/archive/archive_exception.hpp>
#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <boost/crc.hpp>
#include <boost/serialization/array.hpp>
#include <boost/serialization/deque.hpp>
#include <boost/serialization/split_free.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/utility.hpp>
#include <boost/serialization/vector.hpp>

// After vector.hpp: it calls its container's save() and load() unqualified.
#include <boost/serialization/priority_queue.hpp>

#include "adapters/can/log_index_file.h"
#include "runtime/atomic_file.h"
#include "runtime/project_writer.h"

// The public structs a checkpoint holds, member by member (the private ones serialize
// themselves, beside their members). Found by Boost through argument-dependent lookup on its
// version_type, so they live in its namespace.
namespace boost::serialization {

// ar & m1 & m2 & ...: one call that formatting lays out as a list.
template <class Archive, class... Members>
void members(Archive& ar, Members&... m) {
    (ar & ... & m);
}

// A member added to one of these structs changes its size (on the amd64 builds Fovea is made
// for): then serialize it below too, and raise kCheckpointFileVersion.
#define FOVEA_SERIALIZED_SIZE(type, size) \
    static_assert(sizeof(type) == (size), #type " changed: serialize its new member")
FOVEA_SERIALIZED_SIZE(fovea::models::Quality, 2);
FOVEA_SERIALIZED_SIZE(fovea::models::Sample, 24);
FOVEA_SERIALIZED_SIZE(fovea::runtime::alarms::AlarmStatus, 5);
FOVEA_SERIALIZED_SIZE(fovea::runtime::alarms::detail::SignalState, 32);
FOVEA_SERIALIZED_SIZE(fovea::runtime::alarms::ShelvedRecord, 128);
FOVEA_SERIALIZED_SIZE(fovea::runtime::alarms::AlarmView, 120);
FOVEA_SERIALIZED_SIZE(fovea::runtime::alarms::KpiView, 72);
FOVEA_SERIALIZED_SIZE(fovea::runtime::alarms::AlarmSnapshot, 208);
FOVEA_SERIALIZED_SIZE(fovea::runtime::doi::DoiSnapshot, 88);
FOVEA_SERIALIZED_SIZE(fovea::adapters::can::LogIdentity, 16);
#undef FOVEA_SERIALIZED_SIZE

template <class Archive, class T>
void save(Archive& ar, const std::optional<T>& value, unsigned) {
    const bool has = value.has_value();
    ar << has;
    if (has) ar << *value;
}
template <class Archive, class T>
void load(Archive& ar, std::optional<T>& value, unsigned) {
    bool has = false;
    ar >> has;
    if (!has) {
        value.reset();
        return;
    }
    if (!value) value.emplace(T{0});  // RateHistory, the only optional a checkpoint holds
    ar >> *value;
}
template <class Archive, class T>
void serialize(Archive& ar, std::optional<T>& value, unsigned version) {
    split_free(ar, value, version);
}

template <class Archive>
void save(Archive& ar, const fovea::runtime::detail::RelaxedCounter& counter, unsigned) {
    const std::uint64_t value = counter.get();
    ar << value;
}
template <class Archive>
void load(Archive& ar, fovea::runtime::detail::RelaxedCounter& counter, unsigned) {
    std::uint64_t value = 0;
    ar >> value;
    counter = {};
    counter.add(value);
}
template <class Archive>
void serialize(Archive& ar, fovea::runtime::detail::RelaxedCounter& counter, unsigned version) {
    split_free(ar, counter, version);
}

template <class Archive>
void serialize(Archive& ar, fovea::models::Quality& q, unsigned) {
    members(ar, q.severity, q.reason);
}
template <class Archive>
void serialize(Archive& ar, fovea::models::Sample& s, unsigned) {
    members(ar, s.t_ns, s.value, s.signal, s.quality);
}
template <class Archive>
void serialize(Archive& ar, fovea::runtime::alarms::AlarmStatus& s, unsigned) {
    members(ar, s.active, s.acknowledgement, s.shelve, s.suppressed, s.out_of_service);
}
template <class Archive>
void serialize(Archive& ar, fovea::runtime::alarms::detail::SignalState& s, unsigned) {
    members(ar, s.value, s.quality, s.t_ns, s.seen, s.stale, s.never_heard);
}
template <class Archive>
void serialize(Archive& ar, fovea::runtime::alarms::ShelvedRecord& r, unsigned) {
    members(ar, r.alarm, r.kind, r.until_ns, r.active, r.shelved_at_ns, r.user, r.reason);
}
template <class Archive>
void serialize(Archive& ar, fovea::runtime::alarms::AlarmView& v, unsigned) {
    members(ar, v.state, v.previous_state, v.since_ns, v.active, v.questionable, v.first_out,
            v.chattering, v.shelve, v.shelved_until_ns, v.suppressed, v.out_of_service, v.value,
            v.quality, v.signal, v.activated_ns, v.cleared_ns, v.activations, v.annunciations,
            v.operator_note);
}
template <class Archive>
void serialize(Archive& ar, fovea::runtime::alarms::KpiView& k, unsigned) {
    members(ar, k.annunciated, k.in_window, k.peak_in_window, k.average_per_window, k.observed_ns,
            k.flood, k.flood_since_ns, k.first_out_rule, k.floods, k.time_in_flood_ns,
            k.chattering_now, k.chattered);
}
template <class Archive>
void serialize(Archive& ar, fovea::runtime::alarms::AlarmSnapshot& s, unsigned) {
    members(ar, s.t_ns, s.sequence, s.alarms, s.kpis, s.standing, s.long_standing,
            s.commands_applied, s.commands_rejected, s.last_rejection, s.shelving_write_errors,
            s.last_shelving_error);
}
template <class Archive>
void serialize(Archive& ar, fovea::runtime::doi::DoiSnapshot& s, unsigned) {
    members(ar, s.t_ns, s.sequence, s.signals, s.groups, s.group_alarms);
}
template <class Archive>
void serialize(Archive& ar, fovea::adapters::can::LogIdentity& id, unsigned) {
    members(ar, id.size, id.mtime_ns);
}
template <class Archive>
void serialize(Archive& ar, fovea::runtime::CheckpointKey& key, unsigned) {
    members(ar, key.project, key.logs);
}

}  // namespace boost::serialization

namespace fovea::runtime {

namespace {

constexpr std::string_view kMagic = "fovea-checkpoints";

// CRC-64/XZ: the key's hash and the payload's check.
using Crc64 = boost::crc_optimal<64, 0x42F0E1EBA9EA3693, ~0ULL, ~0ULL, true, true>;

std::uint64_t crc64(std::string_view bytes) {
    Crc64 crc;
    crc.process_bytes(bytes.data(), bytes.size());
    return crc.checksum();
}

std::optional<std::string> read_whole(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return std::nullopt;
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// A snapshot as published; a session that never published has none.
template <class Snapshot>
void save_snapshot(boost::archive::binary_oarchive& ar, const std::shared_ptr<const Snapshot>& s) {
    const bool has = s != nullptr;
    ar << has;
    if (has) ar << *s;
}
template <class Snapshot>
std::shared_ptr<const Snapshot> load_snapshot(boost::archive::binary_iarchive& ar) {
    bool has = false;
    ar >> has;
    if (!has) return nullptr;
    auto s = std::make_shared<Snapshot>();
    ar >> *s;
    return s;
}

void save_checkpoint(boost::archive::binary_oarchive& ar, const Checkpoint& c) {
    ar << c.t_ns;
    ar << c.engine->state << c.engine->history;
    ar << c.alarms->state;
    save_snapshot(ar, c.alarms->snapshot);
    ar << c.doi->state;
    save_snapshot(ar, c.doi->snapshot);
}

// Into copies of `blank` (the fresh session's own state), so what the file leaves out (the
// DOI engine's and KPI tracker's settings) is that session's.
Checkpoint load_checkpoint(boost::archive::binary_iarchive& ar, const Checkpoint& blank) {
    Checkpoint c;
    ar >> c.t_ns;
    auto engine = std::make_shared<Engine::Saved>(*blank.engine);
    ar >> engine->state >> engine->history;
    auto alarms = std::make_shared<alarms::AlarmEngine::Saved>(*blank.alarms);
    ar >> alarms->state;
    alarms->snapshot = load_snapshot<alarms::AlarmSnapshot>(ar);
    auto doi = std::make_shared<doi::DoiStage::Saved>(*blank.doi);
    ar >> doi->state;
    doi->snapshot = load_snapshot<doi::DoiSnapshot>(ar);
    c.engine = std::move(engine);
    c.alarms = std::move(alarms);
    c.doi = std::move(doi);
    return c;
}

}  // namespace

models::Expected<CheckpointKey, models::Diagnostic> checkpoint_key(
    const Project& project, const std::vector<std::filesystem::path>& logs,
    const std::vector<std::string>& bus_mappings) {
    CheckpointKey key;
    std::string hashed = fmt::format("{} {}\n", kMagic, kCheckpointFileVersion);
    hashed += write_project(project, project.dir);
    std::vector<std::filesystem::path> files;
    for (const auto& bus : project.buses) files.insert(files.end(), bus.dbc.begin(), bus.dbc.end());
    if (project.alarm_settings.shelving_file)
        files.push_back(*project.alarm_settings.shelving_file);
    for (const auto& file : files) {
        std::error_code missing;
        // A shelving file not written yet is no shelving (alarms/shelving_store.h).
        if (!std::filesystem::exists(file, missing)) {
            hashed += fmt::format("\nno file {}\n", file.string());
            continue;
        }
        const auto bytes = read_whole(file);
        if (!bytes)
            return models::unexpected(
                models::Diagnostic{.file = file.string(), .message = "cannot be read"});
        hashed += fmt::format("\nfile {} {}\n", file.string(), bytes->size());
        hashed += *bytes;
    }
    for (const auto& mapping : bus_mappings) hashed += "\nbus " + mapping;
    key.project = crc64(hashed);
    for (const auto& log : logs) {
        auto identity = adapters::can::identify_log(log);
        if (!identity) return models::unexpected(identity.error());
        key.logs.push_back(*identity);
    }
    return key;
}

Checkpointer::Options kept_checkpoint_options() {
    return {.every_ns = 10'000'000'000, .history_ns = 0, .max_count = 1024};
}

std::string format_checkpoints(const CheckpointKey& key, const KeptCheckpoints& kept) {
    std::ostringstream payload(std::ios::binary);
    {
        boost::archive::binary_oarchive ar(payload);
        ar << key << kept.start_ns;
        std::vector<const Checkpoint*> saved;
        // A DOI stage that followed edited groups (edit mode) is not the project's: left out.
        for (const Checkpoint& c : kept.checkpoints)
            if (!c.doi->state.groups) saved.push_back(&c);
        const std::uint64_t count = saved.size();
        ar << count;
        for (const Checkpoint* c : saved) save_checkpoint(ar, *c);
    }
    const std::string bytes = std::move(payload).str();
    return fmt::format("{} {} {:016x}\n", kMagic, kCheckpointFileVersion, crc64(bytes)) + bytes;
}

models::Expected<KeptCheckpoints, std::string> parse_checkpoints(std::string_view bytes,
                                                                 const CheckpointKey& key,
                                                                 Session& fresh) {
    const std::size_t eol = bytes.find('\n');
    if (eol == std::string_view::npos || !bytes.starts_with(kMagic))
        return models::unexpected(std::string("not a checkpoint file"));
    unsigned version = 0;
    unsigned long long crc = 0;
    if (std::sscanf(std::string(bytes.substr(0, eol)).c_str(), "fovea-checkpoints %u %llx",
                    &version, &crc) != 2)
        return models::unexpected(std::string("its first line is damaged"));
    if (version != kCheckpointFileVersion)
        return models::unexpected(
            fmt::format("made by another version of fovea (format {}, not {})", version,
                        kCheckpointFileVersion));
    const std::string_view payload = bytes.substr(eol + 1);
    if (crc64(payload) != crc)
        return models::unexpected(std::string("damaged (its checksum does not match)"));
    try {
        std::istringstream in(std::string(payload), std::ios::binary);
        boost::archive::binary_iarchive ar(in);
        CheckpointKey made_for;
        KeptCheckpoints kept;
        ar >> made_for >> kept.start_ns;
        if (made_for.logs != key.logs)
            return models::unexpected(
                std::string("the logs changed since it was written (size or time)"));
        if (made_for.project != key.project)
            return models::unexpected(std::string(
                "made for another project, or the project, its DBCs or --bus changed since"));
        const Checkpoint blank = take_checkpoint(fresh, 0);
        std::uint64_t count = 0;
        ar >> count;
        for (std::uint64_t i = 0; i < count; ++i)
            kept.checkpoints.push_back(load_checkpoint(ar, blank));
        return kept;
    } catch (const std::exception& e) {
        return models::unexpected(fmt::format("cannot be read ({})", e.what()));
    }
}

std::filesystem::path checkpoints_beside(const std::filesystem::path& log) {
    return log.string() + ".fovea-checkpoints";
}

std::filesystem::path checkpoints_in_cache(const std::filesystem::path& log) {
    std::filesystem::path file = adapters::can::index_in_cache(log);
    if (!file.empty()) file.replace_extension(".fovea-checkpoints");
    return file;
}

models::Expected<std::filesystem::path, models::Diagnostic> keep_checkpoints(
    const std::filesystem::path& first_log, const CheckpointKey& key, const KeptCheckpoints& kept) {
    const std::string bytes = format_checkpoints(key, kept);
    const std::filesystem::path beside = checkpoints_beside(first_log);
    auto written = write_file_atomically(beside, bytes);
    if (written) return beside;
    const std::filesystem::path cached = checkpoints_in_cache(first_log);
    std::error_code ec;
    if (!cached.empty()) std::filesystem::create_directories(cached.parent_path(), ec);
    if (!cached.empty() && !ec && write_file_atomically(cached, bytes)) return cached;
    models::Diagnostic error = written.error();
    error.message += " (and the cache folder cannot be written either)";
    return models::unexpected(std::move(error));
}

ReadCheckpoints read_checkpoints(const std::filesystem::path& first_log, const CheckpointKey& key,
                                 Session& fresh) {
    ReadCheckpoints read;
    for (const auto& file : {checkpoints_beside(first_log), checkpoints_in_cache(first_log)}) {
        if (file.empty()) continue;
        const auto bytes = read_whole(file);
        if (!bytes) continue;
        read.file = file;
        auto parsed = parse_checkpoints(*bytes, key, fresh);
        if (parsed) {
            read.kept = std::move(*parsed);
            read.refused.clear();
            return read;
        }
        if (read.refused.empty()) read.refused = file.string() + ": " + parsed.error();
    }
    return read;
}

}  // namespace fovea::runtime
