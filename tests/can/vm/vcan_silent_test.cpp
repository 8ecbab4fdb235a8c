// Issue #26 on a real (virtual) bus, inside the VM: a project whose only source is a
// SocketCAN bus that stays silent. Headless commands wait at most the wall time they
// were given, name the bus that delivered nothing, and --timeout gives exit code 1.
// Bounds are generous: qemu without KVM runs several times slower than the host.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/can/vm/fovea_run.h"

namespace fovea::vmtest {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Finished {
    int exit_code = -1;
    Clock::duration took{};
    std::string err;
};

// One fovea command on a project with the single bus 'quiet' on vcan1 (nobody sends).
Finished fovea_on_silent_bus(const std::string& test, std::vector<std::string> args) {
    const std::string dir = "/tmp/" + test;
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string project = dir + "/quiet.toml";
    write_text(project, "[project]\nname = \"Silent bus\"\n\n" + bus_toml("quiet", "vcan1", false) +
                            "\n[[signal]]\nname = \"level\"\n\n[[group]]\nname = \"tank\"\n"
                            "signals = [\"level\"]\nlevels = [\"led\", \"numeric\"]\n");
    std::vector<std::string> argv = {fovea_bin()};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.begin() + 2, project);  // after the command's name
    const auto start = Clock::now();
    Process fovea(argv, dir + "/fovea.out", dir + "/fovea.err");
    Finished f;
    f.exit_code = fovea.wait(120);
    f.took = Clock::now() - start;
    f.err = read_text(dir + "/fovea.err");
    std::fprintf(stderr, "vm: fovea exited with %d after %.1f s; stderr:\n%s", f.exit_code,
                 std::chrono::duration<double>(f.took).count(), f.err.c_str());
    return f;
}

TEST(VcanSilent, RenderAtWaitsThatMuchWallTimeAndNamesTheBus) {
    const std::string png = "/tmp/render_silent/board.png";
    // The offscreen platform plugin and fonts are in the VM (run_vm_tests.sh --host).
    setenv("QT_QPA_PLATFORM", "offscreen", 1);
    setenv("XDG_CACHE_HOME", "/tmp/cache", 1);  // fontconfig's cache (the VM has no /var)
    const auto f = fovea_on_silent_bus("render_silent",
                                       {"render", "--at", "2s", "--size", "320x180", "--out", png});
    EXPECT_EQ(f.exit_code, 0);
    EXPECT_GE(f.took, 2s) << "--at 2s on a live bus is 2 s of wall time";
    EXPECT_LT(f.took, 2s + 30s);
    EXPECT_NE(f.err.find("fovea render: source 'quiet' delivered nothing"), std::string::npos);
    EXPECT_TRUE(fs::exists(png));
}

TEST(VcanSilent, RunForStopsAfterThatWallTimeAndNamesTheBus) {
    const auto f = fovea_on_silent_bus("run_silent", {"run", "--headless", "--for", "2s"});
    EXPECT_EQ(f.exit_code, 0);
    EXPECT_GE(f.took, 2s);
    EXPECT_LT(f.took, 2s + 30s);
    EXPECT_NE(f.err.find("fovea run: source 'quiet' delivered nothing"), std::string::npos);
}

TEST(VcanSilent, TimeoutGivesExitOneAndNamesTheWaitingBus) {
    const auto f = fovea_on_silent_bus("timeout_silent", {"run", "--headless", "--timeout", "1s"});
    EXPECT_EQ(f.exit_code, 1);
    EXPECT_LT(f.took, 1s + 30s);
    EXPECT_NE(f.err.find("fovea run: --timeout 1s ran out, still waiting for source 'quiet' "
                         "(up, nothing delivered"),
              std::string::npos);
}

}  // namespace
}  // namespace fovea::vmtest
