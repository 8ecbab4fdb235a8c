// Sparkplug B against clients nobody here wrote: python3-paho-mqtt with python3-protobuf
// decodes what `fovea edge` publishes, mosquitto_pub's hand-made births and data (and
// bad payloads) reach a control room, and mosquitto's TLS, passwords and ACL hold.
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "tests/sparkplug/fixture.h"

namespace fovea::testing {
namespace {

using namespace std::chrono_literals;

const std::filesystem::path kProtoDir = kSource / "adapters/sparkplug";

int shell(const std::string& command) {
    return std::system(command.c_str());
}

// protoc's text format turned into the wire format: a payload made without our codec.
std::filesystem::path encode_text(const std::filesystem::path& dir, const std::string& name,
                                  const std::string& text) {
    write_text(dir / (name + ".txt"), text);
    const auto bin = dir / (name + ".bin");
    EXPECT_EQ(
        shell("protoc --encode=org.eclipse.tahu.protobuf.Payload -I" + kProtoDir.string() +
              " sparkplug_b.proto < " + (dir / (name + ".txt")).string() + " > " + bin.string()),
        0);
    return bin;
}

void publish_file(int port, const std::string& topic, const std::filesystem::path& file) {
    EXPECT_EQ(shell("mosquitto_pub -h 127.0.0.1 -p " + std::to_string(port) + " -t " + topic +
                    " -f " + file.string()),
              0);
}

std::unique_ptr<Process> start_control_room(const std::filesystem::path& d, const ControlRoom& c) {
    auto project = control_room_project(d / "ctl.toml", c);
    auto p = std::make_unique<Process>(
        std::vector<std::string>{kFovea, "run", "--headless", project.string(), "--samples",
                                 (d / "ctl.csv").string()},
        d / "ctl.out");
    EXPECT_TRUE(p->wait_output("sparkplug 'plant': connected to", 20s)) << p->output();
    return p;
}

TEST(SparkplugInterop, PahoWithProtobufDecodesWhatTheEdgePublishes) {
    const auto d = scratch() / "paho";
    std::filesystem::create_directories(d / "py");
    Mosquitto broker(d / "broker");
    ASSERT_EQ(shell("protoc -I" + kProtoDir.string() + " --python_out=" + (d / "py").string() +
                    " sparkplug_b.proto"),
              0);
    Process listener(
        {"/usr/bin/python3", (kSource / "tests/sparkplug/peers/sparkplug_listener.py").string(),
         std::to_string(broker.port()), "fleet", "a", (d / "py").string(),
         (d / "summary.json").string(), (d / "ready").string()},
        d / "listener.out");
    const auto give_up = std::chrono::steady_clock::now() + 20s;
    while (!std::filesystem::exists(d / "ready") && std::chrono::steady_clock::now() < give_up)
        std::this_thread::sleep_for(20ms);
    ASSERT_TRUE(std::filesystem::exists(d / "ready")) << listener.output();
    const auto log = demo_log(5, 20);
    Process edge(edge_command(broker.url(), "a", {"--log", log.string(), "--speed", "max"}),
                 d / "edge.out");
    ASSERT_TRUE(edge.wait_for(60s));
    ASSERT_EQ(edge.exit_code(), 0) << edge.output();
    ASSERT_TRUE(listener.wait_for(30s)) << listener.output();
    ASSERT_EQ(listener.exit_code(), 0) << listener.output();

    const auto s = nlohmann::json::parse(slurp(d / "summary.json"));
    EXPECT_EQ(s["births"], 1);
    EXPECT_EQ(s["deaths"], 1);
    EXPECT_EQ(s["birth_bdseq"], 0);
    EXPECT_EQ(s["death_bdseq"], 0);
    EXPECT_EQ(s["birth_metrics"].size(), 42u);  // 41 signals and Node Control/Rebirth
    EXPECT_TRUE(s["seq_ok"].get<bool>());
    EXPECT_EQ(s["properties"]["datatype"], 10);  // Double
    EXPECT_EQ(s["properties"]["engUnit"], "degC");
    EXPECT_GT(s["properties"]["expectedPeriodNs"].get<std::int64_t>(), 0);

    // What `fovea replay` of the same log gives, sample for sample.
    Process replay({kFovea, "replay", kDemo.string(), "--log", log.string(), "--headless",
                    "--speed", "max", "--samples", (d / "direct.csv").string()},
                   d / "replay.out");
    ASSERT_EQ(replay.wait(), 0);
    const auto rows = csv_rows(d / "direct.csv");
    EXPECT_EQ(s["samples"].get<std::size_t>(), rows.size());
    for (const auto& row : rows)
        if (field(row, 1) == "coolant_temp") {
            const auto first = s["first_values"]["coolant_temp"];
            EXPECT_EQ(first[0].get<std::int64_t>(), std::llround(std::stod(field(row, 0)) * 1e9));
            EXPECT_EQ(first[1].get<double>(), std::stod(field(row, 2)));
            break;
        }
}

TEST(SparkplugInterop, MosquittoPubBirthAndDataBecomeSignalsAndBadPayloadsAreCounted) {
    const auto d = scratch() / "hand";
    std::filesystem::create_directories(d);
    Mosquitto broker(d / "broker");
    auto ctl = start_control_room(d, {.url = broker.url(),
                                      .nodes = {"hand"},
                                      .time = "wall",
                                      .extra = "discovery = \"20s\"",
                                      .alarms = false});
    const auto birth = encode_text(d, "birth", R"(timestamp: 1700000000000 seq: 0
metrics { name: "bdSeq" datatype: 4 long_value: 3 }
metrics { name: "pressure" alias: 1 datatype: 10 timestamp: 1700000000000 double_value: 1.0
  properties { keys: "engUnit" values { type: 12 string_value: "bar" } } }
metrics { name: "level" alias: 2 datatype: 3 timestamp: 1700000000000 int_value: 0 }
)");
    const auto data = encode_text(d, "data", R"(timestamp: 1700000001000 seq: 1
metrics { alias: 1 timestamp: 1700000001000 double_value: 2.5 }
metrics { alias: 2 timestamp: 1700000001000 int_value: 4294967295 }
)");
    const auto odd = encode_text(d, "odd", R"(timestamp: 1700000002000 seq: 2
metrics { alias: 9 timestamp: 1700000002000 double_value: 1 }
metrics { alias: 1 timestamp: 1700000002000 string_value: "high" }
metrics { alias: 1 timestamp: 1700000002000 double_value: 3.5 }
)");
    const int port = broker.port();
    publish_file(port, "spBv1.0/fleet/NBIRTH/hand", birth);
    ASSERT_TRUE(ctl->wait_output("node 'hand' online", 20s)) << ctl->output();
    publish_file(port, "spBv1.0/fleet/NDATA/hand", data);
    EXPECT_EQ(shell("mosquitto_pub -h 127.0.0.1 -p " + std::to_string(port) +
                    " -t spBv1.0/fleet/NDATA/hand -m garbage-not-protobuf"),
              0);
    // Truncated: a real payload cut in the middle.
    std::string cut = slurp(data);
    write_text(d / "cut.bin", cut.substr(0, cut.size() / 2));
    publish_file(port, "spBv1.0/fleet/NDATA/hand", d / "cut.bin");
    publish_file(port, "spBv1.0/fleet/NDATA/hand", odd);
    ASSERT_TRUE(ctl->wait_output("spBv1.0/fleet/NDATA/hand: not a Sparkplug B payload", 10s));
    std::this_thread::sleep_for(500ms);
    EXPECT_EQ(ctl->kill(SIGINT), 0) << ctl->output();
    const std::string out = ctl->output();
    EXPECT_NE(out.find("2 bad payloads, 1 unknown aliases, 1 wrong datatypes"), std::string::npos)
        << out;
    const auto rows = sample_rows(d / "ctl.csv");
    std::vector<std::string> expected = {"1700000001.000000,hand.pressure,2.5,bar,good",
                                         "1700000001.000000,hand.level,-1,,good",
                                         "1700000002.000000,hand.pressure,3.5,bar,good"};
    ASSERT_GE(rows.size(), 3u);
    EXPECT_EQ(std::vector<std::string>(rows.begin(), rows.begin() + 3), expected);
}

// A CA of our own, a broker certificate for 127.0.0.1 signed by it, passwords and an
// ACL that lets each edge write only its own node's topics.
void make_tls_broker_files(const std::filesystem::path& d) {
    const std::string q = d.string();
    ASSERT_EQ(shell("cd " + q +
                    " && openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=fovea-test-ca "
                    "-keyout ca.key -out ca.crt 2>/dev/null"
                    " && openssl req -newkey rsa:2048 -nodes -subj /CN=127.0.0.1 -keyout "
                    "server.key -out server.csr 2>/dev/null"
                    " && printf 'subjectAltName=IP:127.0.0.1\\n' > san.ext"
                    " && openssl x509 -req -in server.csr -CA ca.crt -CAkey ca.key "
                    "-CAcreateserial -days 2 -extfile san.ext -out server.crt 2>/dev/null"
                    " && mosquitto_passwd -b -c passwd ctl ctl-secret"
                    " && mosquitto_passwd -b passwd edge_a a-secret"
                    " && printf 'ctl-secret\\n' > ctl.pw && printf 'a-secret\\n' > a.pw"
                    " && printf 'wrong\\n' > wrong.pw"),
              0);
    write_text(
        d / "acl",
        "user ctl\ntopic readwrite spBv1.0/#\n\n"
        "user edge_a\ntopic write spBv1.0/fleet/NBIRTH/a\ntopic write spBv1.0/fleet/NDATA/a\n"
        "topic write spBv1.0/fleet/NDEATH/a\ntopic read spBv1.0/fleet/NCMD/a\n"
        "topic read spBv1.0/STATE/#\ntopic write fovea/alarms/fleet/a\n");
}

TEST(SparkplugInterop, TlsPasswordsAndAnAclKeepEachEdgeToItsOwnTopics) {
    const auto d = scratch() / "tls";
    std::filesystem::create_directories(d);
    make_tls_broker_files(d);
    const std::string q = d.string();
    Mosquitto broker(d / "broker", "allow_anonymous false\npassword_file " + q + "/passwd\n" +
                                       "acl_file " + q + "/acl\ncafile " + q + "/ca.crt\n" +
                                       "certfile " + q + "/server.crt\nkeyfile " + q +
                                       "/server.key\n");
    auto ctl = start_control_room(
        d, {.url = broker.url(true),
            .nodes = {"a", "b"},
            .extra = "username = \"ctl\"\npassword_file = \"ctl.pw\"\nca_file = \"ca.crt\"\n"
                     "discovery = \"8s\"",
            .alarms = false});
    const auto log = demo_log(6, 10);
    const std::vector<std::string> tls = {"--ca-file",      (d / "ca.crt").string(),
                                          "--username",     "edge_a",
                                          "--log",          log.string(),
                                          "--speed",        "max",
                                          "--primary-host", "ctl"};
    auto with = [&](std::vector<std::string> more, const std::string& password) {
        more.insert(more.end(), tls.begin(), tls.end());
        more.push_back("--password-file");
        more.push_back((d / password).string());
        return more;
    };
    Process a(edge_command(broker.url(true), "a", with({}, "a.pw")), d / "edge-a.out");
    // edge_a's account posing as node b: the broker drops what the ACL does not allow.
    Process b(edge_command(broker.url(true), "b", with({}, "a.pw")), d / "edge-b.out");
    // And a wrong password gets nowhere.
    Process wrong(edge_command(broker.url(true), "a2", with({"--wait", "3s"}, "wrong.pw")),
                  d / "edge-wrong.out");
    ASSERT_TRUE(a.wait_for(60s));
    EXPECT_EQ(a.exit_code(), 0) << a.output();
    ASSERT_TRUE(b.wait_for(60s));
    ASSERT_TRUE(wrong.wait_for(60s));
    EXPECT_NE(wrong.output().find("not authorised"), std::string::npos) << wrong.output();
    EXPECT_NE(wrong.output().find("0 births"), std::string::npos) << wrong.output();
    EXPECT_TRUE(ctl->wait_output("node 'a' offline (NDEATH", 30s)) << ctl->output();
    // Node b is never born, so the death is among the messages kept during discovery,
    // said before the run is under way and has its Ctrl-C handler.
    std::this_thread::sleep_for(1s);
    EXPECT_EQ(ctl->kill(SIGINT), 0) << ctl->output();
    const auto rows = sample_rows(d / "ctl.csv");
    EXPECT_GT(node_samples(rows, "a").size(), 1000u);
    EXPECT_TRUE(node_samples(rows, "b").empty());
    EXPECT_EQ(ctl->output().find("node 'b' online"), std::string::npos) << ctl->output();
}

}  // namespace
}  // namespace fovea::testing
