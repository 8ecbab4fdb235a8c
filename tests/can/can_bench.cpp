// CAN decode and log parsing throughput, side by side with baselines in the same run:
//  - decode: the precomputed extraction against a bit-by-bit decoder (the per-bit loop
//    the DBC format describes) on the real Toyota and Hyundai DBCs;
//  - candump, ASC and BLF parse+decode (what a replay does per frame) against Debian's
//    python3-can reading the same file (python-can only parses: it decodes nothing,
//    which favours it);
//  - `fovea convert` (read + write) candump -> BLF and BLF -> candump in MB/s of input,
//    against python-can's LogReader -> Logger on the same files.
// The log: the demo vehicle's frames (fovea sim's data), candump written by Fovea, the
// ASC made from it by can-utils' log2asc, the BLF by Fovea's BLF writer.

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "adapters/can/candump.h"
#include "adapters/can/decoder.h"
#include "adapters/can/detail/dbc_parser.h"
#include "adapters/can/log_reader.h"
#include "adapters/can/log_writer.h"
#include "adapters/sim/demo_can.h"
#include "tests/bench/bench.h"

namespace {

namespace can = fovea::adapters::can;
namespace sim = fovea::adapters::sim;

std::string data_dir() {
    const char* root = std::getenv("FOVEA_TEST_DATA");
    return std::string(root ? root : "tests/data") + "/can/";
}

can::Database load(const std::string& name) {
    fovea::models::Diagnostics d;
    auto db = can::load_dbc(data_dir() + "dbc/" + name, d);
    if (!db) std::abort();
    return std::move(*db);
}

// Every message of the DBCs once, with random payloads of the message's length.
std::vector<can::CanFrame> frames_for(const std::vector<can::Database>& dbs) {
    std::mt19937 rng(1);
    std::vector<can::CanFrame> frames;
    for (const auto& db : dbs)
        for (const auto& m : db.messages) {
            if (m.signals.empty()) continue;
            can::CanFrame f;
            f.id = m.id;
            f.flags =
                (m.extended ? can::CanFrame::kExtended : 0) | (m.size > 8 ? can::CanFrame::kFd : 0);
            f.len = static_cast<std::uint8_t>(m.size);
            for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
            frames.push_back(f);
        }
    return frames;
}

const std::vector<can::Database>& real_dbcs() {
    static const std::vector<can::Database> dbs{load("opendbc__toyota_nodsu_pt_generated.dbc"),
                                                load("opendbc__hyundai_2015_ccan.dbc")};
    return dbs;
}

void BM_DecodeRealDbcs(benchmark::State& state) {
    can::Decoder decoder(real_dbcs(), {});
    const auto frames = frames_for(real_dbcs());
    std::vector<can::DecodedValue> values(decoder.max_signals());
    std::uint64_t signals = 0, count = 0;
    for (auto _ : state) {
        for (const auto& f : frames) {
            signals += decoder.decode(f, values);
            benchmark::DoNotOptimize(values.data());
        }
        count += frames.size();
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(signals));
    state.counters["frames/s"] =
        benchmark::Counter(static_cast<double>(count), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DecodeRealDbcs);

// The baseline: walk every signal's bits one by one (what a decoder without
// precomputation does), same frames, same physical scaling.
void BM_DecodeRealDbcsBitByBit(benchmark::State& state) {
    const auto frames = frames_for(real_dbcs());
    can::Decoder lookup(real_dbcs(), {});
    std::vector<std::vector<int>> bits(lookup.signal_count());
    for (std::uint32_t i = 0; i < lookup.signal_count(); ++i)
        can::detail::for_each_bit_positions(*lookup.signal(i).def, bits[i]);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> range(lookup.message_count(), {0, 0});
    for (std::uint32_t i = 0; i < lookup.signal_count(); ++i) {
        auto& r = range[lookup.signal(i).message_index];
        if (r.second == 0) r.first = i;
        r.second = i + 1;
    }
    std::uint64_t signals = 0;
    for (auto _ : state) {
        for (const auto& f : frames) {
            const int m = lookup.find(f);
            for (std::uint32_t i = range[static_cast<std::size_t>(m)].first;
                 i < range[static_cast<std::size_t>(m)].second; ++i) {
                const auto& s = *lookup.signal(i).def;
                std::uint64_t v = 0;
                if (s.order == can::ByteOrder::LittleEndian) {
                    for (std::size_t k = 0; k < bits[i].size(); ++k)
                        v |= static_cast<std::uint64_t>(
                                 (f.data[bits[i][k] / 8] >> (bits[i][k] % 8)) & 1)
                             << k;
                } else {
                    for (int pos : bits[i]) v = v << 1 | ((f.data[pos / 8] >> (pos % 8)) & 1);
                }
                double x = static_cast<double>(v);
                if (s.is_signed && s.length < 64 && (v >> (s.length - 1)) & 1)
                    x = static_cast<double>(
                        static_cast<std::int64_t>(v | (~std::uint64_t{0} << s.length)));
                benchmark::DoNotOptimize(x * s.factor + s.offset);
                ++signals;
            }
        }
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(signals));
}
BENCHMARK(BM_DecodeRealDbcsBitByBit);

FOVEA_BENCH_RATE("CAN decode, real DBCs (toyota+hyundai)", "BM_DecodeRealDbcs",
                 "bit-by-bit decoder", "BM_DecodeRealDbcsBitByBit", "Msignals/s", 1e-6);

// ---- logs ---------------------------------------------------------------------------

struct Logs {
    std::string candump, asc, blf;
    std::uint64_t frames = 0;
};

const Logs& logs() {
    static const Logs l = [] {
        Logs out;
        const auto dir = std::filesystem::temp_directory_path() / "fovea_can_bench";
        std::filesystem::create_directories(dir);
        out.candump = (dir / "demo.log").string();
        out.asc = (dir / "demo.asc").string();
        out.blf = (dir / "demo.blf").string();
        auto blf = can::create_log_writer(out.blf, can::LogFormat::Blf, std::nullopt);
        if (!blf) std::abort();
        fovea::models::Diagnostics d;
        auto link = sim::DemoCanLink::create(*sim::load_sim_dbc({}, d));
        std::vector<fovea::models::SignalId> ids(sim::demo_signals().size());
        for (std::size_t i = 0; i < ids.size(); ++i)
            ids[i] = static_cast<fovea::models::SignalId>(i);
        sim::DemoVehicle vehicle(ids, 1, 1'700'000'000'000'000'000);
        std::FILE* f = std::fopen(out.candump.c_str(), "wb");
        can::CandumpWriter writer(f);
        std::vector<fovea::models::Sample> samples;
        std::vector<can::CanFrame> frames;
        for (int second = 1; second <= 600; ++second) {  // 10 minutes of the demo bus
            samples.clear();
            frames.clear();
            vehicle.generate(1'700'000'000'000'000'000 + second * 1'000'000'000LL, samples);
            (*link)->encode(samples, frames);
            for (const auto& fr : frames) {
                writer.write(fr, "vcan0");
                (*blf)->write(fr, "vcan0");
            }
        }
        if (!(*blf)->finish()) std::abort();
        out.frames = writer.frames_written();
        std::fclose(f);
        const std::string cmd =
            "log2asc -I " + out.candump + " -O " + out.asc + " vcan0 2>/dev/null";
        if (std::system(cmd.c_str()) != 0)
            std::fprintf(stderr, "can_bench: log2asc failed; ASC rows skipped\n");
        return out;
    }();
    return l;
}

can::Decoder demo_decoder() {
    fovea::models::Diagnostics d;
    return can::Decoder({*sim::load_sim_dbc({}, d)}, {});
}

// One pass over a log: read every frame and decode it. Returns frames per second.
double parse_and_decode_once(can::Decoder& decoder, const std::string& path,
                             std::uint64_t* bytes = nullptr) {
    std::vector<can::CanFrame> batch(1024);
    std::vector<can::DecodedValue> values(decoder.max_signals());
    const auto start = std::chrono::steady_clock::now();
    auto reader = can::open_log(path);
    if (!reader) std::abort();
    while (const std::size_t n = (*reader)->read(batch))
        for (std::size_t i = 0; i < n; ++i) {
            decoder.decode(batch[i], values);
            benchmark::DoNotOptimize(values.data());
        }
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (bytes) *bytes = (*reader)->stats().bytes;
    return static_cast<double>((*reader)->stats().frames) / s;
}

void parse_and_decode(benchmark::State& state, const std::string& path) {
    auto decoder = demo_decoder();
    std::uint64_t bytes = 0, total_bytes = 0;
    for (auto _ : state) {
        parse_and_decode_once(decoder, path, &bytes);
        total_bytes += bytes;
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(logs().frames * state.iterations()));
    state.SetBytesProcessed(static_cast<std::int64_t>(total_bytes));
}

void BM_CandumpParseDecode(benchmark::State& state) {
    parse_and_decode(state, logs().candump);
}
BENCHMARK(BM_CandumpParseDecode)->Unit(benchmark::kMillisecond);
void BM_AscParseDecode(benchmark::State& state) {
    parse_and_decode(state, logs().asc);
}
BENCHMARK(BM_AscParseDecode)->Unit(benchmark::kMillisecond);
void BM_BlfParseDecode(benchmark::State& state) {
    parse_and_decode(state, logs().blf);
}
BENCHMARK(BM_BlfParseDecode)->Unit(benchmark::kMillisecond);

// python-can reading the same file, timed inside Python (interpreter start excluded).
double python_can_frames_per_second(const std::string& path, const std::string& reader) {
    const std::string script =
        std::string("import can,time,sys;p=sys.argv[1];t=time.perf_counter();") +
        "n=sum(1 for _ in can." + reader + "(p));print(n/(time.perf_counter()-t))";
    const std::string cmd = "/usr/bin/python3 -c '" + script + "' " + path;
    std::FILE* p = popen(cmd.c_str(), "r");
    if (!p) return 0;
    double rate = 0;
    if (std::fscanf(p, "%lf", &rate) != 1) rate = 0;
    pclose(p);
    return rate;
}

// Ours (best of five passes) and python-can on the same files, one after the other.
void BM_CompareWithPythonCan(benchmark::State& state) {
    for (auto _ : state) {
        auto decoder = demo_decoder();
        struct Row {
            const std::string& path;
            const char *metric, *reader, *counter;
        };
        for (const Row& row : {Row{logs().candump, "candump parse+decode (demo bus, 10 min)",
                                   "CanutilsLogReader", "candump_ratio"},
                               Row{logs().asc, "ASC parse+decode (log2asc of the demo log)",
                                   "ASCReader", "asc_ratio"},
                               Row{logs().blf, "BLF parse+decode (the demo log in zlib containers)",
                                   "BLFReader", "blf_ratio"}}) {
            if (!std::filesystem::exists(row.path)) continue;
            double ours = 0;
            for (int round = 0; round < 5; ++round)
                ours = std::max(ours, parse_and_decode_once(decoder, row.path));
            const double peer = python_can_frames_per_second(row.path, row.reader);
            fovea::bench::report(row.metric, ours * 1e-6,
                                 std::string("python-can ") + row.reader + " (parse only)",
                                 peer * 1e-6, "Mframes/s", fovea::bench::Better::Higher);
            state.counters[row.counter] = peer > 0 ? ours / peer : 0;
        }
    }
}
BENCHMARK(BM_CompareWithPythonCan)->Iterations(1)->Unit(benchmark::kSecond);

// One conversion as `fovea convert` does it; returns MB of input per second.
double convert_once(const std::string& in, const std::string& out, can::LogFormat format) {
    const auto start = std::chrono::steady_clock::now();
    auto reader = can::open_log(in);
    if (!reader) std::abort();
    auto writer = can::create_log_writer(out, format, (*reader)->measurement_start_ns());
    if (!writer) std::abort();
    std::vector<can::CanFrame> batch(4096);
    while (const std::size_t n = (*reader)->read(batch))
        for (std::size_t i = 0; i < n; ++i)
            (*writer)->write(batch[i], (*reader)->bus_names()[batch[i].bus]);
    if (!(*writer)->finish()) std::abort();
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return static_cast<double>(std::filesystem::file_size(in)) * 1e-6 / s;
}

// python-can's LogReader -> Logger (what can.logconvert does), timed inside Python.
double python_can_convert_mb_per_second(const std::string& in, const std::string& out) {
    const std::string script =
        "import can,os,time,sys;i,o=sys.argv[1],sys.argv[2];t=time.perf_counter();"
        "w=can.Logger(o);[w.on_message_received(m) for m in can.LogReader(i)];w.stop();"
        "print(os.path.getsize(i)/1e6/(time.perf_counter()-t))";
    const std::string cmd = "/usr/bin/python3 -c '" + script + "' " + in + " " + out;
    std::FILE* p = popen(cmd.c_str(), "r");
    if (!p) return 0;
    double rate = 0;
    if (std::fscanf(p, "%lf", &rate) != 1) rate = 0;
    pclose(p);
    return rate;
}

void BM_ConvertWithPythonCan(benchmark::State& state) {
    const auto dir = std::filesystem::temp_directory_path() / "fovea_can_bench";
    for (auto _ : state) {
        struct Row {
            const std::string& in;
            std::string out;
            can::LogFormat format;
            const char* metric;
        };
        for (const Row& row : {Row{logs().candump, (dir / "converted.blf").string(),
                                   can::LogFormat::Blf, "convert candump -> BLF"},
                               Row{logs().blf, (dir / "converted.log").string(),
                                   can::LogFormat::Candump, "convert BLF -> candump"}}) {
            double ours = 0;
            for (int round = 0; round < 3; ++round)
                ours = std::max(ours, convert_once(row.in, row.out, row.format));
            const double peer = python_can_convert_mb_per_second(row.in, row.out);
            fovea::bench::report(row.metric, ours, "python-can LogReader -> Logger", peer, "MB/s",
                                 fovea::bench::Better::Higher);
        }
    }
}
BENCHMARK(BM_ConvertWithPythonCan)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
