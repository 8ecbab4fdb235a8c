#include "runtime/project_writer.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;

// Every test also runs with FOVEA_CHECK_WRITER=1, which makes load_project() check the
// round trip of each project it loads (project_loader.cpp); these tests check what that
// cannot: keys at values no other test uses, paths across folders, the text itself, and
// saving.
class ProjectWriter : public ::testing::Test {
  protected:
    void SetUp() override {
        fs::create_directories(dir_ / "project");
        fs::create_directories(dir_ / "elsewhere");
    }

    fs::path write(const fs::path& file, const std::string& text) {
        std::ofstream(file) << text;
        return file;
    }
    static std::string read(const fs::path& file) { return fovea::testing::read_file(file); }
    Project load(const fs::path& file) {
        auto p = load_project(file);
        EXPECT_TRUE(p) << (p ? "" : p.error().str());
        return p ? std::move(*p) : Project{};
    }

    fovea::testing::TempDir dir_{"writer_test"};
};

// Every key the loader reads, each at a value other than its default.
constexpr const char* kEveryKey = R"([project]
name = "every key"
description = "one of each"
history = "15min"
stale_factor = 4.5
model = "car.obj"
editable = false
allow_outside = true

[[bus]]
name = "sim"
kind = "sim"
seed = 7
dbc = "a.dbc"
speed = 2.5

[[bus]]
name = "body"
kind = "socketcan"
interface = "vcan1"
dbc = ["a.dbc", "b.dbc"]
fd = true
transmit = true
j1939 = true
record = false

[[bus]]
name = "plant"
kind = "sparkplug"
broker = "mqtts://broker.plant:8883"
group = "plant"
nodes = ["line1", "line2"]
username = "ctl"
password_file = "ctl.pw"
ca_file = "ca.crt"
host_id = "ctl"
time = "data"
keepalive = "30s"
discovery = "8s"

[record]
dir = "rec"
flush = "250ms"
rotate_size = 65536
rotate_every = "10min"
sync = true

[[device]]
name = "plc"
kind = "modbus-tcp"
host = "10.0.0.7"
port = 1502
connect_timeout = "1500ms"
unit = 17
response_timeout = "250ms"
byte_timeout = "20ms"
uncertain_after = 2
bad_after = 5
backoff_min = "50ms"
backoff_max = "5s"
max_registers = 60
max_bits = 800
max_gap = 3
write_log = "writes.log"

[[device.poll]]
name = "fast"
period = "250ms"

[[device.poll.register]]
signal = "pump_state"
address = 40
type = "int16"
word_order = "little"
byte_order = "little"
scale = 0.5
offset = -3
unit = "rpm"
description = "pump state"
enum = { 0 = "off", 1 = "on", 10 = "fault" }
writable = true

[[device.poll.register]]
signal = "flag"
table = "input"
type = "bit"
bit = 12
address = 7
count = 3

[[device]]
name = "drive"
kind = "modbus-rtu"
serial = "/dev/ttyUSB0"
baud = 9600
parity = "odd"
data_bits = 7
stop_bits = 2

[[device.poll]]
period = "2s"

[[device.poll.register]]
signal = "coil"
table = "coil"
address = 3

[[signal]]
name = "derived"
unit = "bar"
min = -1
max = 11.5
period = "100ms"
description = "computed elsewhere"

[alarms]
shelving_file = "shelved.tsv"
max_shelve = "2h"
kpi_window = "5min"
flood_start = 20
flood_end = 8
chatter_count = 5
chatter_window = "30s"
standing_after = "12h"

[[alarm]]
name = "Rate"
kind = "rate"
signal = "pump_state"
limit = 2.5
deadband = 0.5
direction = "falling"
window = "5s"
on_delay = "1s"
off_delay = "2s"
realarm = "1min"
priority = "critical"
message = "falling fast"
suppress_when = ["derived < 3", "flag0 >= -1.5"]
suppress_hold = "3s"
out_of_service = true

[[alarm]]
name = "Bit"
kind = "state"
signal = "pump_state"
bit = 3
priority = "low"

[[alarm]]
name = "Value"
kind = "state"
signal = "pump_state"
limit = 10

[[alarm]]
name = "Spread"
kind = "deviation"
signal = ["flag0", "flag1", "flag2"]
limit = 0.25

[[alarm]]
name = "Quiet"
kind = "stale"
signal = "derived"

[doi]
unacknowledged = 0.9
returned_unacknowledged = 0.7
acknowledged = 0.5
fade = "10s"
lens_radius = 300
lens_inner = 60
focus_region = "golden"
region_radius = 150
region_weight = 0.25
out_of_valid_range = 0.75
flood_attenuation = 0.6
rise = "100ms"
fall = "1s"
max_rate = 4

[[anchor]]
name = "hub"
position = [1.25, -0.5, 0.3]

[camera]
azimuth = 120
elevation = -10
fov = 50
projection = "orthographic"
distance = 7.5
target = [0, 0.5, 1]

[layout]
fill = 0.3
min_distance = 10
hysteresis = 0.1
doi_caps_level = false
doi_orders_levels = false

[[group]]
name = "pump"
caption = "Pump"
signals = ["pump_state", "derived"]
anchor = "hub"
labels = ["state", "d"]
unit = "%"
min = -5
max = 105
valid_min = 0
valid_max = 100
valid_message = "out of range"
scale = false
actual_value = false
background = "panel.png"
base = "hex"
decimals = 3
digits = 4
history = "30s"
history_marks = 5
intervals = [{ below = 1, text = "off", icon = "traffic-off" }, { text = "on", icon = "check" }]
led = "value"
led_threshold = 0.25
levels = ["led", { kind = "numeric", base = "bin", decimals = 0 }, "icon", "texts", { kind = "trace", history = "1min" }]

[[group]]
name = "flags"
signals = ["flag0", "flag1"]

[volume]
file = "scan.nii"
labels = "labels.nii"
label_table = "labels.json"
thresholds = [0.1, 0.5]
global = "mip"
gradients = "central"

[[volume.object]]
object = 4
signals = ["derived"]

[volume.object.focus]
mode = "surface"
colour = "#ff8000"
opacity = 0.9
iso = 0.4
shaded = false

[volume.object.context]
mode = "contour"
window = [0.2, 0.8]
alpha = 0.3
contour = "depth"
gradient_window = [0.1, 0.9]
exponent = 3
level_lines = 4

[[volume.object]]
object = "block"

[volume.object.style]
mode = "hide"

[sdof]
enabled = false
board = true
threshold = 0.6
step = 3
max_blur = 14.5
transition = "250ms"
auto_focus = false
auto_focus_after = "30s"
window = "2min"
passes = 2
reduce_above = 0
)";

void make_referenced_files(const fs::path& dir) {
    std::ofstream(dir / "car.obj") << "v 0 0 0\nv 1 0 0\nl 1 2\n";
    for (const char* name : {"a.dbc", "b.dbc", "panel.png", "scan.nii", "labels.nii", "labels.json",
                             "ctl.pw", "ca.crt"})
        std::ofstream(dir / name) << "";
}

// Paths as the loader resolved them, made absolute, so two loads from different folders
// can be compared.
Project with_absolute_paths(Project p) {
    auto fix = [](fs::path& path) { path = fs::absolute(path).lexically_normal(); };
    auto fix_opt = [&](std::optional<fs::path>& path) {
        if (path) fix(*path);
    };
    fix_opt(p.model);
    for (auto& bus : p.buses)
        for (auto& d : bus.dbc) fix(d);
    for (auto& bus : p.sparkplug_buses) {
        if (!bus.connection.password_file.empty()) fix(bus.connection.password_file);
        if (!bus.connection.ca_file.empty()) fix(bus.connection.ca_file);
    }
    fix_opt(p.record.dir);
    for (auto& dev : p.devices)
        if (!dev.device.write_log.empty()) fix(dev.device.write_log);
    fix_opt(p.alarm_settings.shelving_file);
    for (auto& g : p.groups) {
        auto fix_options = [&](models::display::Options& o) {
            if (!o.background.empty()) o.background = fs::absolute(o.background).lexically_normal();
        };
        fix_options(g.options);
        for (auto& l : g.lod) fix_options(l.level.options);
    }
    if (p.volume) {
        fix_opt(p.volume->file);
        fix_opt(p.volume->labels);
        fix_opt(p.volume->label_table);
    }
    p.file.clear();
    p.dir.clear();
    return p;
}

TEST_F(ProjectWriter, EveryKeyAtAValueOtherThanItsDefaultComesBack) {
    make_referenced_files(dir_ / "project");
    const Project original = load(write(dir_ / "project/every.toml", kEveryKey));
    ASSERT_EQ(original.devices.size(), 2u);  // the file was read in full
    ASSERT_EQ(original.sparkplug_buses.size(), 1u);
    ASSERT_TRUE(original.volume);
    EXPECT_NE(original, Project{});

    const std::string text = write_project(original, dir_ / "project");
    const Project again = load(write(dir_ / "project/again.toml", text));
    EXPECT_EQ(with_absolute_paths(again), with_absolute_paths(original)) << text;
    // Written again, the text is the same: nothing drifts from one save to the next.
    EXPECT_EQ(write_project(again, dir_ / "project"), text);
}

TEST_F(ProjectWriter, PathsAreWrittenRelativeToTheFolderOfTheNewFile) {
    make_referenced_files(dir_ / "project");
    Project original = load(write(dir_ / "project/every.toml", kEveryKey));
    ASSERT_TRUE(original.allow_outside);
    const std::string text = write_project(original, dir_ / "elsewhere");
    EXPECT_NE(text.find("model = \"../project/car.obj\""), std::string::npos) << text;
    const Project moved = load(write(dir_ / "elsewhere/moved.toml", text));
    EXPECT_EQ(with_absolute_paths(moved), with_absolute_paths(original));
}

// Without allow_outside the loader refuses a relative path out of the file's folder
// (docs/project-file.md "Paths"), so the writer writes such a path absolute.
TEST_F(ProjectWriter, PathsOutOfTheNewFilesFolderAreWrittenAbsolute) {
    make_referenced_files(dir_ / "project");
    Project original = load(write(dir_ / "project/every.toml", kEveryKey));
    original.allow_outside = false;
    const std::string text = write_project(original, dir_ / "elsewhere");
    EXPECT_NE(text.find("model = \"" + (dir_ / "project/car.obj").string() + "\""),
              std::string::npos)
        << text;
    EXPECT_EQ(text.find("../"), std::string::npos) << text;
    const Project moved = load(write(dir_ / "elsewhere/moved.toml", text));
    EXPECT_EQ(with_absolute_paths(moved), with_absolute_paths(original));
}

TEST_F(ProjectWriter, TheRepositorysProjectsComeBackFromAnotherFolder) {
    for (const char* file : {"models/demo/demo.toml", "docs/examples/vcan.toml",
                             "docs/examples/modbus-loopback.toml"}) {
        SCOPED_TRACE(file);
        const Project original = load(fs::path(FOVEA_SOURCE_DIR) / file);
        const fs::path copy = dir_ / "elsewhere" / fs::path(file).filename();
        write(copy, write_project(original, copy.parent_path()));
        EXPECT_EQ(with_absolute_paths(load(copy)), with_absolute_paths(original));
    }
}

TEST_F(ProjectWriter, KeysAtTheirDefaultsAreLeftOut) {
    const Project p = load(write(dir_ / "project/p.toml",
                                 "[project]\nname = \"x\"\nhistory = \"10min\"\n"
                                 "[[bus]]\nname = \"sim\"\nkind = \"sim\"\nseed = 1\n"
                                 "[doi]\nfade = \"30s\"\n"
                                 "[[group]]\nname = \"g\"\nsignals = [\"a\"]\n"
                                 "levels = [\"led\", \"numeric\", \"bar\"]\n"));
    EXPECT_EQ(write_project(p, dir_ / "project"),
              "[project]\nname = \"x\"\n\n"
              "[[bus]]\nname = \"sim\"\nkind = \"sim\"\n\n"
              "[[group]]\nname = \"g\"\nsignals = [\"a\"]\n");
}

TEST_F(ProjectWriter, StringsAreEscapedAndDurationsExact) {
    Project p;
    p.name = "quote \" backslash \\ tab \t";
    p.history_ns = 1'500'000'001;  // no unit but ns divides it
    const fs::path file = write(dir_ / "project/p.toml", write_project(p, dir_ / "project"));
    const Project again = load(file);
    EXPECT_EQ(again.name, p.name);
    EXPECT_EQ(again.history_ns, p.history_ns);
    EXPECT_NE(read(file).find("history = \"1500000001ns\""), std::string::npos) << read(file);
    // TOML lets a tab stand in a basic string; quote and backslash are escaped.
    EXPECT_NE(read(file).find("name = \"quote \\\" backslash \\\\ tab \t\""), std::string::npos)
        << read(file);
}

TEST_F(ProjectWriter, SaveReplacesTheFileWithTheWrittenText) {
    make_referenced_files(dir_ / "project");
    const fs::path file = dir_ / "project/every.toml";
    const Project original = load(write(file, kEveryKey));
    const auto saved = save_project(original, file);
    ASSERT_TRUE(saved) << saved.error().str();
    EXPECT_EQ(read(file), write_project(original, dir_ / "project"));
    EXPECT_FALSE(fs::exists(file.string() + ".saving"));
    EXPECT_EQ(with_absolute_paths(load(file)), with_absolute_paths(original));
}

TEST_F(ProjectWriter, SaveIntoAMissingFolderNamesTheFileAndKeepsNothingHalfWritten) {
    const fs::path file = dir_ / "missing/p.toml";
    const auto saved = save_project(Project{}, file);
    ASSERT_FALSE(saved);
    EXPECT_EQ(saved.error().file, file.string());
    EXPECT_NE(saved.error().message.find("cannot save the project: creating"), std::string::npos)
        << saved.error().message;
    EXPECT_FALSE(fs::exists(dir_ / "missing"));
}

}  // namespace
}  // namespace fovea::runtime
