#include "adapters/can/dbc.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/can/test_util.h"

namespace fovea::adapters::can {
namespace {

using test::data_path;

Database parse(std::string_view text, models::Diagnostics& d) {
    return parse_dbc(text, "t.dbc", d);
}

const DbcSignal* find_signal(const DbcMessage& m, std::string_view name) {
    for (const auto& s : m.signals)
        if (s.name == name) return &s;
    return nullptr;
}

// Every real DBC in tests/data parses with no error; the ones their authors broke on
// purpose give the located warnings a careful tool gives.
TEST(Dbc, EveryRealDbcParsesWithoutErrors) {
    std::size_t files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(data_path("dbc"))) {
        models::Diagnostics d;
        const auto db = load_dbc(entry.path(), d);
        ASSERT_TRUE(db) << entry.path();
        EXPECT_FALSE(d.has_errors()) << d.str();
        ++files;
        const std::string name = entry.path().filename().string();
        if (name.starts_with("opendbc__") || name.starts_with("canboat__")) {
            EXPECT_GT(db->messages.size(), 2u) << name;
        }
    }
    EXPECT_EQ(files, 29u);
}

TEST(Dbc, ReadsMessagesSignalsAndAttributesOfFoobar) {
    models::Diagnostics d;
    const auto db = load_dbc(data_path("dbc/cantools__foobar.dbc"), d);
    ASSERT_TRUE(db);
    EXPECT_EQ(db->version, "2.0");
    EXPECT_EQ(db->nodes, (std::vector<std::string>{"FOO", "BAR", "FIE", "FUM"}));
    const auto* fum = db->find_message("Fum");
    ASSERT_TRUE(fum);
    EXPECT_TRUE(fum->extended);
    EXPECT_EQ(fum->id, 0x12331u);
    EXPECT_EQ(fum->size, 5u);
    EXPECT_EQ(fum->senders, (std::vector<std::string>{"FOO"}));
    const auto* fam = find_signal(*fum, "Fam");
    ASSERT_TRUE(fam);
    ASSERT_EQ(fam->labels.size(), 2u);
    EXPECT_EQ(fam->labels[1].label, "Enabled");
    const auto* foo = find_signal(*db->find_message("Foo"), "Foo");
    ASSERT_TRUE(foo);
    EXPECT_EQ(foo->order, ByteOrder::BigEndian);
    EXPECT_TRUE(foo->is_signed);
    EXPECT_DOUBLE_EQ(foo->factor, 0.01);
    EXPECT_DOUBLE_EQ(foo->offset, 250);
    EXPECT_DOUBLE_EQ(foo->min, 229.53);
    EXPECT_EQ(foo->unit, "degK");
    EXPECT_EQ(db->find_message("Foo")->comment, "Foo.");
    EXPECT_EQ(find_signal(*db->find_message("Bar"), "Binary32")->type, ValueType::Float32);
    EXPECT_EQ(db->find_message("Bar")->senders, (std::vector<std::string>{"FOO", "BAR"}));
    EXPECT_TRUE(db->find_message("CanFd")->fd);
    EXPECT_EQ(db->attributes.at("DBName").text, "TheBusName");
    EXPECT_DOUBLE_EQ(*db->attributes.at("Baudrate").number, 125000);
}

TEST(Dbc, UsesGenMsgCycleTimeAndVFrameFormat) {
    models::Diagnostics d;
    const auto fd = load_dbc(data_path("dbc/cantools__fd_test.dbc"), d);
    ASSERT_TRUE(fd);
    int fd_messages = 0;
    for (const auto& m : fd->messages) fd_messages += m.fd;
    EXPECT_EQ(fd_messages, 2);  // ExtendedCAN_FD and StandardCAN_FD, both with DLC 8
    const std::string text =
        "BO_ 100 Fast: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|0] \"\" X\n"
        "BO_ 101 Slow: 8 ECU\n SG_ B : 0|8@1+ (1,0) [0|0] \"\" X\n"
        "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n"
        "BA_DEF_DEF_ \"GenMsgCycleTime\" 100;\n"
        "BA_ \"GenMsgCycleTime\" BO_ 100 10;\n";
    const auto db = parse(text, d);
    EXPECT_EQ(db.messages.at(0).cycle_time_ns, 10'000'000);
    EXPECT_EQ(db.messages.at(1).cycle_time_ns, 100'000'000);  // the BA_DEF_DEF_ default
}

// A cycle time no int64 of nanoseconds holds (the fuzzer's 9e31 ms) is none at all.
TEST(Dbc, ACycleTimeBeyondWhatNanosecondsHoldIsNone) {
    models::Diagnostics d;
    const std::string text =
        "BO_ 100 Fast: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|0] \"\" X\n"
        "BA_DEF_ BO_ \"GenMsgCycleTime\" FLOAT 0 1e40;\n"
        "BA_ \"GenMsgCycleTime\" BO_ 100 9.01235e+31;\n";
    const auto db = parse(text, d);
    EXPECT_EQ(db.messages.at(0).cycle_time_ns, 0);
}

// Found by the dbc fuzz harness (tests/fuzz/corpus/dbc/regression_enum_index_huge): an
// ENUM attribute's index beyond size_t was converted before it was compared (UB).
TEST(Dbc, AnEnumIndexBeyondItsNamesKeepsTheNumber) {
    models::Diagnostics d;
    const std::string text =
        "BO_ 100 Fast: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|0] \"\" X\n"
        "BA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"J1939PG\";\n"
        "BA_ \"VFrameFormat\" BO_ 100 7.89012e+28;\n"
        "BA_ \"VFrameFormat\" BO_ 100 1;\n";
    const auto db = parse(text, d);
    EXPECT_TRUE(db.messages.at(0).j1939);  // the valid index, given last, names J1939PG
    models::Diagnostics huge;
    const auto only_huge = parse(text.substr(0, text.rfind("BA_ ")), huge);
    EXPECT_FALSE(only_huge.messages.at(0).j1939);
    EXPECT_FALSE(huge.has_errors()) << huge.str();
}

TEST(Dbc, J1939FromProtocolType) {
    models::Diagnostics d;
    EXPECT_TRUE(load_dbc(data_path("dbc/cantools__j1939.dbc"), d)->j1939);
    EXPECT_TRUE(
        load_dbc(data_path("dbc/csselectronics__CSS-Electronics-SAE-J1939-DEMO.dbc"), d)->j1939);
    EXPECT_FALSE(load_dbc(data_path("dbc/cantools__motohawk.dbc"), d)->j1939);
    EXPECT_EQ(j1939_pgn(0x0CF00400), 0xF004u);  // PDU2: the group extension stays
    EXPECT_EQ(j1939_pgn(0x18EAFF00), 0xEA00u);  // PDU1: the destination address goes
}

TEST(Dbc, LongNamesReplaceTheShortenedOnes) {
    models::Diagnostics d;
    const auto db = load_dbc(data_path("dbc/cantools__long_names.dbc"), d);
    ASSERT_TRUE(db);
    bool long_message = false, long_signal = false, long_node = false;
    for (const auto& m : db->messages) {
        long_message |= m.name.size() > 32;
        for (const auto& s : m.signals) long_signal |= s.name.size() > 32;
    }
    for (const auto& n : db->nodes) long_node |= n.size() > 32;
    EXPECT_TRUE(long_message);
    EXPECT_TRUE(long_signal);
    EXPECT_TRUE(long_node);
    EXPECT_TRUE(db->find_message("SS123456789012345678901234567890") == nullptr ||
                db->find_message("SS123456789012345678901234567890")->name.size() <= 32);
}

TEST(Dbc, Cp1252CommentsBecomeUtf8) {
    const std::string text =
        "BU_: N\nCM_ BU_ N \"caf\xE9 \x80 \x93\";\nBO_ 1 M: 8 N\n SG_ T : 0|8@1+ (1,0) [0|0] \"\xB0"
        "C\" N\n";
    models::Diagnostics d;
    const auto db = parse(text, d);
    EXPECT_FALSE(d.has_errors()) << d.str();
    EXPECT_EQ(db.messages.at(0).signals.at(0).unit,
              "\xC2\xB0"
              "C");  // degree sign
    models::Diagnostics d2;
    const auto real = load_dbc(data_path("dbc/cantools__cp1252.dbc"), d2);
    ASSERT_TRUE(real);
    EXPECT_FALSE(d2.has_errors()) << d2.str();
}

TEST(Dbc, MultiplexingSimpleExtendedAndCascaded) {
    models::Diagnostics d;
    const auto db = load_dbc(data_path("dbc/cantools__multiplex_2.dbc"), d);
    ASSERT_TRUE(db);
    const auto* m = db->find_message("Extended");
    ASSERT_TRUE(m);
    const auto& s1 = *find_signal(*m, "S1");
    EXPECT_TRUE(s1.multiplexor);
    EXPECT_EQ(m->signals.at(static_cast<std::size_t>(s1.mux_switch)).name, "S0");
    const auto& s4 = *find_signal(*m, "S4");
    EXPECT_EQ(m->signals.at(static_cast<std::size_t>(s4.mux_switch)).name, "S1");
    const auto* shared = db->find_message("Shared");
    const auto& ranged = *find_signal(*shared, "S1");
    EXPECT_EQ(ranged.mux_ranges,
              (std::vector<std::pair<std::uint64_t, std::uint64_t>>{{1, 1}, {3, 3}}));
    EXPECT_EQ(find_signal(*shared, "S2")->mux_ranges,
              (std::vector<std::pair<std::uint64_t, std::uint64_t>>{{2, 5}}));
    EXPECT_EQ(find_signal(*db->find_message("ExtendedTypes"), "S10")->type, ValueType::Float32);
    EXPECT_TRUE(d.items().empty()) << d.str();  // nested muxes that never coexist do not "overlap"
}

TEST(Dbc, CrlfFilesParse) {
    models::Diagnostics d;
    const auto db = load_dbc(data_path("dbc/opendbc__mazda_rx8.dbc"), d);
    ASSERT_TRUE(db);
    EXPECT_EQ(db->messages.size(), 7u);
    for (const auto& m : db->messages)
        for (const auto& s : m.signals) EXPECT_EQ(s.unit.find('\r'), std::string::npos);
}

TEST(Dbc, ReportsLayoutProblemsWithLocations) {
    models::Diagnostics d;
    const auto db = load_dbc(data_path("dbc/cantools__bad_message_length.dbc"), d);
    ASSERT_EQ(d.items().size(), 1u);
    EXPECT_NE(d.items()[0].str().find(
                  "cantools__bad_message_length.dbc:40:2: warning: signal 'Signal1' (bit 8) "
                  "does not fit in the 1-byte message 'Message1'"),
              std::string::npos);
    models::Diagnostics d199;
    const auto broken = load_dbc(data_path("dbc/cantools__issue_199.dbc"), d199);
    ASSERT_TRUE(broken);
    EXPECT_TRUE(broken->messages.empty());  // every message has a standard ID above 0x7FF
    ASSERT_FALSE(d199.items().empty());
    EXPECT_NE(
        d199.items()[0].str().find("issue_199.dbc:45:5: warning: standard message ID 0x10630000 of "
                                   "'DriverDoorStatus' is longer than 11 bits"),
        std::string::npos);
}

TEST(Dbc, SyntaxErrorsAreLocatedAndParsingGoesOn) {
    const std::string text =
        "VERSION \"1\"\n"
        "BO_ 10 A: 8 N\n"
        " SG_ X : 0|8@2+ (1,0) [0|0] \"\" N\n"    // byte order 2
        " SG_ Y : 8|8@1+ (1,0 [0|0] \"\" N\n"     // missing ')'
        " SG_ Z : 16|70@1+ (1,0) [0|0] \"\" N\n"  // 70 bits
        " SG_ W : 0|8@1+ (1,0) [0|0] \"\" N\n"
        " SG_ V : 4|8@1+ (1,0) [0|0] \"\" N\n"  // overlaps W
        "BO_ 4000 B: 9 N\n"                     // standard ID too long, DLC 9 not legal
        "BO_ 11 C: 9 N\n"
        "VAL_ 99 Q 1 \"x\";\n";
    models::Diagnostics d;
    const auto db = parse(text, d);
    std::vector<std::string> got;
    for (const auto& i : d.items()) got.push_back(i.str());
    ASSERT_EQ(got.size(), 7u) << d.str();
    EXPECT_EQ(got[0],
              "t.dbc:3:14: error: the byte order must be 1 (Intel, little endian) or 0 (Motorola, "
              "big endian)");
    EXPECT_EQ(got[1], "t.dbc:4:22: error: expected ')' after the offset, found '['");
    EXPECT_EQ(got[2], "t.dbc:5:13: error: signal 'Z' is 70 bits long; Fovea decodes 1 to 64");
    EXPECT_NE(
        got[3].find("t.dbc:8:5: warning: standard message ID 0xFA0 of 'B' is longer than 11 bits"),
        std::string::npos);
    EXPECT_EQ(got[4],
              "t.dbc:9:11: warning: message 'C' has size 9, which is not a CAN or CAN FD length "
              "(0..8, 12, 16, 20, 24, 32, 48, 64)");
    EXPECT_EQ(got[5], "t.dbc:10:6: warning: no message with ID 99 (BO_ 99) in this file");
    EXPECT_EQ(got[6], "t.dbc:7:2: warning: signals 'W' and 'V' of message 'A' overlap (bit 4)");
    ASSERT_EQ(db.messages.size(), 2u);
    EXPECT_EQ(db.messages[0].signals.size(), 2u);  // W and V
}

}  // namespace
}  // namespace fovea::adapters::can
