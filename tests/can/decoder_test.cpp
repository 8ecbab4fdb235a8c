#include "adapters/can/decoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <sstream>

#include "adapters/can/detail/dbc_parser.h"
#include "tests/can/test_util.h"
#include "tests/support/files.h"

namespace fovea::adapters::can {
namespace {

using test::data_path;

Database load(const std::string& name) {
    models::Diagnostics d;
    auto db = load_dbc(data_path("dbc/" + name), d);
    EXPECT_TRUE(db) << d.str();
    return db ? std::move(*db) : Database{};
}

CanFrame frame(std::uint32_t id, bool extended, std::string_view hex) {
    CanFrame f;
    f.id = id;
    f.flags = extended ? CanFrame::kExtended : 0;
    f.len = static_cast<std::uint8_t>(hex.size() / 2);
    if (f.len > 8) f.flags |= CanFrame::kFd;
    for (std::size_t i = 0; i < f.len; ++i)
        f.data[i] =
            static_cast<std::uint8_t>(std::stoul(std::string(hex.substr(2 * i, 2)), nullptr, 16));
    return f;
}

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, sep);) out.push_back(item);
    return out;
}

// The frames of expected/decode_cases.csv decode to exactly the values listed there:
// the values cantools' test suite asserts, and hand-derived ones (PROVENANCE.md).
TEST(Decoder, DecodesWhatTheDbcAuthorsAssert) {
    std::istringstream cases(fovea::testing::read_file(data_path("expected/decode_cases.csv")));
    int rows = 0;
    for (std::string line; std::getline(cases, line);) {
        if (line.empty() || line[0] == '#') continue;
        const auto cols = split(line, ',');
        ASSERT_EQ(cols.size(), 5u) << line;
        SCOPED_TRACE(cols[0] + " (" + cols[1] + ")");
        Decoder decoder({load(cols[1])}, {});
        const bool extended = cols[2].back() == 'x';
        const auto id = static_cast<std::uint32_t>(std::stoul(cols[2], nullptr, 16));
        std::vector<DecodedValue> values(decoder.max_signals());
        Decoder::Result result{};
        const std::size_t n = decoder.decode(frame(id, extended, cols[3]), values, &result);
        ASSERT_EQ(result, Decoder::Result::Decoded);
        std::map<std::string, std::pair<double, std::string>> got;
        for (std::size_t i = 0; i < n; ++i) {
            const std::string* label = decoder.label(values[i]);
            got[decoder.signal(values[i].signal).def->name] = {values[i].value,
                                                               label ? *label : ""};
        }
        std::map<std::string, std::pair<double, std::string>> want;
        if (cols[4] != "-")
            for (const auto& item : split(cols[4], ';')) {
                const auto eq = item.find('='), colon = item.find(':');
                const std::string value = item.substr(
                    eq + 1, colon == std::string::npos ? std::string::npos : colon - eq - 1);
                want[item.substr(0, eq)] = {
                    std::stod(value), colon == std::string::npos ? "" : item.substr(colon + 1)};
            }
        ASSERT_EQ(got.size(), want.size());
        for (const auto& [name, v] : want) {
            ASSERT_TRUE(got.contains(name)) << name;
            EXPECT_DOUBLE_EQ(got[name].first, v.first) << name;
            EXPECT_EQ(got[name].second, v.second) << name;
        }
        ++rows;
    }
    EXPECT_GE(rows, 20);
}

TEST(Decoder, Full64BitRawValuesKeepEveryBit) {
    Decoder decoder({load("cantools__foobar.dbc")}, {});
    std::vector<DecodedValue> v(decoder.max_signals());
    const auto f = frame(0x12333, true, "EFCDAB8967452301EFBEADDEEFBEADDE" + std::string(96, '0'));
    ASSERT_EQ(decoder.decode(f, v), 2u);
    EXPECT_EQ(static_cast<std::uint64_t>(v[1].raw), 0xDEADBEEFDEADBEEFull);
    EXPECT_EQ(static_cast<std::uint64_t>(v[0].raw), 0x0123456789ABCDEFull);
}

TEST(Decoder, ShortFramesDecodeWhatFitsAndCountTheRest) {
    Decoder decoder({load("cantools__motohawk.dbc")}, {});
    std::vector<DecodedValue> v(decoder.max_signals());
    EXPECT_EQ(decoder.decode(frame(0x1F0, false, "0011"), v), 2u);  // Temperature needs 3 bytes
    EXPECT_EQ(decoder.decode(frame(0x1F0, false, ""), v), 0u);
    EXPECT_EQ(decoder.decode(frame(0x1F0, false, "C006E0000000000000"), v), 3u);  // 9 bytes: longer
    const auto& s = decoder.stats();
    EXPECT_EQ(s.short_frames, 2u);
    EXPECT_EQ(s.long_frames, 1u);
    EXPECT_EQ(s.signals_missing, 1u + 3u);
    EXPECT_EQ(s.signals, 5u);
}

TEST(Decoder, CountsUnknownRemoteAndErrorFrames) {
    Decoder decoder({load("cantools__motohawk.dbc")}, {});
    std::vector<DecodedValue> v(decoder.max_signals());
    Decoder::Result r{};
    EXPECT_EQ(decoder.decode(frame(0x1F1, false, "00"), v, &r), 0u);
    EXPECT_EQ(r, Decoder::Result::Unknown);
    EXPECT_EQ(decoder.decode(frame(0x1F0, true, "00"), v, &r),
              0u);  // same number, extended: another ID
    EXPECT_EQ(r, Decoder::Result::Unknown);
    auto remote = frame(0x1F0, false, "");
    remote.flags |= CanFrame::kRemote;
    EXPECT_EQ(decoder.decode(remote, v, &r), 0u);
    EXPECT_EQ(r, Decoder::Result::Ignored);
    EXPECT_EQ(decoder.stats().unknown, 2u);
    EXPECT_EQ(decoder.stats().ignored, 1u);
}

// canboat's DBC gives NMEA 2000 messages with priority 6 and source 0xFE: the frames of a
// real boat match only by PGN (SOURCES.md: 93% of the sample's frames have a PGN in it).
TEST(Decoder, J1939MatchesByPgnWhenAsked) {
    auto reader = open_log(data_path("logs/canboat__candumpSample3.txt"));
    ASSERT_TRUE(reader);
    const auto frames = test::read_all(**reader);
    Decoder by_id({load("canboat__canboat.dbc")}, {});
    Decoder by_pgn({load("canboat__canboat.dbc")}, {.j1939 = true});
    std::vector<DecodedValue> v(by_pgn.max_signals());
    for (const auto& f : frames) {
        by_id.decode(f, v);
        by_pgn.decode(f, v);
    }
    EXPECT_LT(by_id.stats().decoded, frames.size() / 10);
    EXPECT_GT(by_pgn.stats().decoded, frames.size() * 9 / 10);
    EXPECT_EQ(by_pgn.stats().decoded + by_pgn.stats().unknown, frames.size());
}

// SAE J1939-71 5.1.4: EEC1's engine speed (16 bits, 0.125 rpm) from the CSS Electronics
// DBC, which declares its messages J1939PG by default.
TEST(Decoder, J1939IndicatorsDecodeAsBadQuality) {
    Decoder decoder({load("csselectronics__CSS-Electronics-SAE-J1939-DEMO.dbc")}, {});
    std::vector<DecodedValue> v(decoder.max_signals());
    auto engine_speed = [&](std::string_view hex) {
        EXPECT_EQ(decoder.decode(frame(0x0CF004FE, true, hex), v), 1u);
        return v[0];
    };
    const DecodedValue running = engine_speed("000000401F000000");  // raw 0x1F40
    EXPECT_DOUBLE_EQ(running.value, 1000.0);
    EXPECT_TRUE(running.quality.is_good());
    const DecodedValue highest = engine_speed("000000FFFA000000");  // 0xFAFF: the top valid
    EXPECT_DOUBLE_EQ(highest.value, 0xFAFF * 0.125);
    EXPECT_TRUE(highest.quality.is_good());
    const DecodedValue missing = engine_speed("000000FFFF000000");
    EXPECT_TRUE(std::isnan(missing.value));
    EXPECT_EQ(missing.raw, 0xFFFF);
    EXPECT_EQ(missing.quality, models::Quality::bad(models::QualityReason::NotAvailable));
    const DecodedValue failed = engine_speed("00000010FE000000");
    EXPECT_TRUE(std::isnan(failed.value));
    EXPECT_EQ(failed.quality, models::Quality::bad(models::QualityReason::SensorFailure));
}

// Discrete parameters (J1939-71 5.1.5) use their top patterns; signed, float and odd-width
// signals have no indicator, and neither has a message the DBC does not declare J1939, even
// when the bus matches it by PGN (NMEA 2000 reserves other patterns).
TEST(Decoder, J1939IndicatorsOnlyWhereTheRuleApplies) {
    auto signal = [](std::string name, std::uint32_t start, std::uint32_t length) {
        DbcSignal s;
        s.name = std::move(name);
        s.start_bit = start;
        s.length = length;
        return s;
    };
    DbcMessage m;
    m.id = 0x18FEF100;
    m.extended = true;
    m.size = 8;
    m.signals = {signal("two", 0, 2), signal("four", 2, 4), signal("twelve", 8, 12),
                 signal("signed16", 24, 16), signal("byte", 40, 8)};
    m.signals[3].is_signed = true;
    Database declared;
    declared.j1939 = true;
    declared.messages = {m};
    Database plain;
    plain.messages = {m};
    const CanFrame all_ones = frame(0x18FEF100, true, "FFFFFFFFFFFFFFFF");
    const CanFrame errors = frame(0x18FEF100, true, "BA00000000FE0000");  // 10, 1110, byte 0xFE
    auto qualities = [](Decoder& d, const CanFrame& f) {
        std::vector<DecodedValue> v(d.max_signals());
        std::map<std::string, models::Quality> out;
        const std::size_t n = d.decode(f, v);
        for (std::size_t i = 0; i < n; ++i) out[d.signal(v[i].signal).def->name] = v[i].quality;
        return out;
    };
    using models::Quality;
    using models::QualityReason;
    Decoder j1939({declared}, {});
    auto q = qualities(j1939, all_ones);
    EXPECT_EQ(q["two"], Quality::bad(QualityReason::NotAvailable));
    EXPECT_EQ(q["four"], Quality::bad(QualityReason::NotAvailable));
    EXPECT_EQ(q["byte"], Quality::bad(QualityReason::NotAvailable));
    EXPECT_TRUE(q["twelve"].is_good());
    EXPECT_TRUE(q["signed16"].is_good());
    q = qualities(j1939, errors);
    EXPECT_EQ(q["two"], Quality::bad(QualityReason::SensorFailure));
    EXPECT_EQ(q["four"], Quality::bad(QualityReason::SensorFailure));
    EXPECT_EQ(q["byte"], Quality::bad(QualityReason::SensorFailure));
    Decoder by_pgn({plain}, {.j1939 = true});
    for (const auto& [name, quality] : qualities(by_pgn, all_ones))
        EXPECT_TRUE(quality.is_good()) << name;
}

// Bit by bit, the slow way the DBC format describes (dbc_parser.h's for_each_bit), as an
// independent reference for the precomputed extraction at every position and length.
std::uint64_t reference_raw(const DbcSignal& s, const std::array<std::uint8_t, 64>& data) {
    std::vector<int> bits;
    detail::for_each_bit_positions(s, bits);
    std::uint64_t v = 0;
    if (s.order == ByteOrder::LittleEndian) {
        for (std::size_t k = 0; k < bits.size(); ++k)
            v |= static_cast<std::uint64_t>((data[bits[k] / 8] >> (bits[k] % 8)) & 1) << k;
    } else {
        for (int pos : bits) v = v << 1 | ((data[pos / 8] >> (pos % 8)) & 1);
    }
    return v;
}

TEST(Decoder, MatchesABitByBitReferenceAtEveryPositionAndLength) {
    std::mt19937_64 rng(7);
    for (int order = 0; order < 2; ++order)
        for (std::uint32_t length = 1; length <= 64; ++length) {
            Database db;
            DbcMessage m;
            m.id = 0x100;
            m.size = 64;
            for (std::uint32_t start = 0; start < 512; start += 3) {
                DbcSignal s;
                s.name = "s" + std::to_string(start);
                s.start_bit = start;
                s.length = length;
                s.order = order ? ByteOrder::BigEndian : ByteOrder::LittleEndian;
                s.is_signed = start % 2;
                bool fits = true;
                detail::for_each_bit(s, [&](int pos) { return fits = pos < 512; });
                if (fits) m.signals.push_back(s);
            }
            db.messages.push_back(m);
            Decoder decoder({db}, {});
            std::vector<DecodedValue> values(decoder.max_signals());
            CanFrame f;
            f.id = 0x100;
            f.len = 64;
            f.flags = CanFrame::kFd;
            for (int round = 0; round < 4; ++round) {
                for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
                const std::size_t n = decoder.decode(f, values);
                ASSERT_EQ(n, m.signals.size());
                for (std::size_t i = 0; i < n; ++i) {
                    const auto& s = *decoder.signal(values[i].signal).def;
                    std::uint64_t want = reference_raw(s, f.data);
                    if (s.is_signed && length < 64 && (want >> (length - 1)) & 1)
                        want |= ~std::uint64_t{0} << length;
                    ASSERT_EQ(static_cast<std::uint64_t>(values[i].raw), want)
                        << s.name << " length " << length << (order ? " Motorola" : " Intel");
                }
            }
        }
}

TEST(Decoder, WideMultiplexorsUseTheSparseTable) {
    const std::string text =
        "BO_ 5 M: 8 N\n"
        " SG_ Sw M : 0|16@1+ (1,0) [0|0] \"\" N\n"
        " SG_ A m1000 : 16|8@1+ (1,0) [0|0] \"\" N\n"
        " SG_ B m40000 : 16|8@1+ (2,0) [0|0] \"\" N\n";
    models::Diagnostics d;
    Decoder decoder({parse_dbc(text, "t.dbc", d)}, {});
    std::vector<DecodedValue> v(decoder.max_signals());
    ASSERT_EQ(decoder.decode(frame(5, false, "E803070000000000"), v), 2u);  // Sw = 1000
    EXPECT_EQ(decoder.signal(v[1].signal).def->name, "A");
    ASSERT_EQ(decoder.decode(frame(5, false, "409C070000000000"), v), 2u);  // Sw = 40000
    EXPECT_EQ(decoder.signal(v[1].signal).def->name, "B");
    EXPECT_DOUBLE_EQ(v[1].value, 14);
    EXPECT_EQ(decoder.decode(frame(5, false, "0100070000000000"), v), 1u);  // no signal for 1
}

}  // namespace
}  // namespace fovea::adapters::can
