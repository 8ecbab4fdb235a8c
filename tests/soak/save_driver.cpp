// The writer and the judge of the kill -9 soak (tests/soak/kill_save.sh). `save-project`
// and `save-shelving` replace one file over and over, as fast as they can, alternating
// between two versions, until they are killed; `check-project` and `check-shelving`
// then say whether the file under its name is one of those versions, whole. The
// versions are computed by the same code the product saves with (save_in_place() for a
// board edit, save_shelving() for a shelving change), so "whole" means byte for byte.
//
//   fovea_soak_driver save-project FILE      FILE: a copy of tests/data/edit/commented.toml
//   fovea_soak_driver check-project FILE ORIGINAL
//   fovea_soak_driver save-shelving FILE
//   fovea_soak_driver check-shelving FILE
//
// Exit status of the checks: 0 the file is one of the versions (printed: "original" or
// "edited", "first" or "second"), 1 it is not (the reason on stderr), 2 usage.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "runtime/alarms/shelving_store.h"
#include "runtime/project.h"
#include "runtime/project_edit.h"

namespace {

namespace fs = std::filesystem;
using fovea::runtime::Project;
using fovea::runtime::alarms::ShelvedRecord;

std::string read_all(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// The board edit a person makes by dragging an anchor: wheel_rl moves between two places.
Project with_anchor_moved(Project project, bool second) {
    for (auto& a : project.anchors)
        if (a.name == "wheel_rl")
            a.position = second ? glm::vec3{-0.9f, 0.78f, 0.32f} : glm::vec3{-1.1f, 0.7f, 0.3f};
    return project;
}

int fail(const std::string& why) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return 1;
}

int save_project_forever(const fs::path& file) {
    for (bool second = false;; second = !second) {
        const std::string original = read_all(file);
        auto loaded = fovea::runtime::load_project(file);
        if (!loaded) return fail(loaded.error().str());
        if (auto saved = save_in_place(original, *loaded, with_anchor_moved(*loaded, second));
            !saved)
            return fail(saved.error().str());
    }
}

// The texts a save can leave: the original, then the two edits as each follows the other.
int check_project(const fs::path& file, const fs::path& original_file) {
    const std::string original = read_all(original_file);
    fs::path scratch = file;
    scratch += ".check.toml";
    std::vector<std::string> versions{original};
    for (int i = 0; i < 3; ++i) {
        std::ofstream(scratch, std::ios::binary) << versions.back();
        auto loaded = fovea::runtime::load_project(scratch);
        if (!loaded) return fail(loaded.error().str());
        auto next = fovea::runtime::edit_project_text(versions.back(), *loaded,
                                                      with_anchor_moved(*loaded, i % 2 == 1));
        if (!next) return fail(next.error().str());
        versions.push_back(*next);
    }
    fs::remove(scratch);
    if (versions[3] != versions[1])
        return fail("the edits do not alternate between two texts; the check cannot judge");
    const std::string now = read_all(file);
    for (const auto& v : versions)
        if (now == v) {
            auto reloaded = fovea::runtime::load_project(file);
            if (!reloaded)
                return fail("the file is a saved version but does not load: " +
                            reloaded.error().str());
            std::puts(now == original ? "original" : "edited");
            return 0;
        }
    return fail(file.string() + ": " + std::to_string(now.size()) +
                " bytes, neither the old project nor the new one");
}

std::vector<ShelvedRecord> shelving_version(bool second) {
    std::vector<ShelvedRecord> records{{.alarm = "CoolantHigh",
                                        .until_ns = 3'600'000'000'000,
                                        .shelved_at_ns = 1'000,
                                        .user = "op",
                                        .reason = "sensor swap"}};
    if (second)
        records.push_back({.alarm = "BatteryLow",
                           .kind = fovea::runtime::alarms::ShelveKind::OneShot,
                           .active = true,
                           .shelved_at_ns = 2'000,
                           .user = "night shift",
                           .reason = "cold start, known"});
    return records;
}

int save_shelving_forever(const fs::path& file) {
    for (bool second = false;; second = !second)
        if (const auto error = save_shelving(file, shelving_version(second)); !error.empty())
            return fail(error);
}

int check_shelving(const fs::path& file) {
    const std::string now = read_all(file);
    fs::path scratch = file;
    scratch += ".check";
    for (bool second : {false, true}) {
        if (const auto error = save_shelving(scratch, shelving_version(second)); !error.empty())
            return fail(error);
        if (read_all(scratch) != now) continue;
        fs::remove(scratch);
        auto loaded = fovea::runtime::alarms::load_shelving(file);
        if (!loaded) return fail(loaded.error().str());
        if (loaded->size() != shelving_version(second).size()) return fail("records lost");
        std::puts(second ? "second" : "first");
        return 0;
    }
    fs::remove(scratch);
    return fail(file.string() + ": " + std::to_string(now.size()) +
                " bytes, neither the old shelving nor the new one");
}

}  // namespace

int main(int argc, char** argv) {
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (args.size() == 2 && args[0] == "save-project") return save_project_forever(args[1]);
    if (args.size() == 3 && args[0] == "check-project") return check_project(args[1], args[2]);
    if (args.size() == 2 && args[0] == "save-shelving") return save_shelving_forever(args[1]);
    if (args.size() == 2 && args[0] == "check-shelving") return check_shelving(args[1]);
    std::fprintf(stderr,
                 "usage: fovea_soak_driver save-project|check-project|save-shelving|"
                 "check-shelving FILE [ORIGINAL]\n");
    return 2;
}
