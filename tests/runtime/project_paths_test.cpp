// The path rule of docs/project-file.md "Paths" (issue #24 item 4), key by key: a relative
// path resolves against the project file's folder, one that leaves it through ".." or
// through a symbolic link inside it is refused where it was written, and one written
// absolute, or in a project with allow_outside = true, is taken as the user wrote it.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "runtime/project.h"
#include "runtime/project_writer.h"
#include "tests/support/files.h"

namespace fovea::runtime {
namespace {

namespace fs = std::filesystem;

// One path key: a project of one section with a line `key = <path>`, and the file (or
// folder) the path names.
struct PathKey {
    const char* key;
    const char* section;     // the lines before the path's
    const char* target;      // the file it names, created in "outside" and in "project"
    const char* after = "";  // the lines after it
};

const std::vector<PathKey>& path_keys() {
    static const std::vector<PathKey> keys = {
        {"model", "[project]\n", "car.obj"},
        {"backdrop", "[project]\n", "panel.png"},
        {"model", "[[view]]\nname = \"v\"\n", "car.obj"},
        {"backdrop", "[[view]]\nname = \"v\"\n", "panel.png"},
        {"dbc", "[[bus]]\nname = \"sim\"\nkind = \"sim\"\n", "a.dbc"},
        {"password_file",
         "[[bus]]\nname = \"plant\"\nkind = \"sparkplug\"\nbroker = \"mqtt://localhost\"\n"
         "group = \"plant\"\nusername = \"ctl\"\n",
         "ctl.pw"},
        {"ca_file",
         "[[bus]]\nname = \"plant\"\nkind = \"sparkplug\"\nbroker = \"mqtts://localhost\"\n"
         "group = \"plant\"\n",
         "ca.crt"},
        {"dir", "[record]\n", "rec"},
        {"write_log", "[[device]]\nname = \"plc\"\nkind = \"modbus-tcp\"\nhost = \"127.0.0.1\"\n",
         "writes.log",
         "[[device.poll]]\nname = \"p\"\nperiod = \"1s\"\n"
         "[[device.poll.register]]\nsignal = \"level\"\naddress = 0\n"},
        {"shelving_file", "[alarms]\n", "shelved.tsv"},
        {"background", "[[signal]]\nname = \"a\"\n[[group]]\nname = \"g\"\nsignals = [\"a\"]\n",
         "panel.png"},
        {"file", "[volume]\n", "scan.nii"},
        {"labels", "[volume]\nfile = \"scan.nii\"\n", "labels.nii"},
        {"label_table", "[volume]\nfile = \"scan.nii\"\n", "labels.json"},
    };
    return keys;
}

class ProjectPaths : public ::testing::Test {
  protected:
    void SetUp() override {
        for (const char* folder : {"project", "outside"}) {
            fs::create_directories(dir_ / folder / "rec");
            std::ofstream(dir_ / folder / "car.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
            for (const char* name : {"panel.png", "a.dbc", "ctl.pw", "ca.crt", "writes.log",
                                     "shelved.tsv", "scan.nii", "labels.nii", "labels.json"})
                std::ofstream(dir_ / folder / name) << "";
        }
        // A link inside the project's folder to the folder beside it.
        fs::create_directory_symlink(dir_ / "outside", dir_ / "project" / "link");
    }

    // The project of `key` with its path written as `path`; `[project] allow_outside`
    // first when `allow`.
    fs::path write(const PathKey& key, const std::string& path, bool allow = false) {
        const fs::path file = dir_ / "project" / "p.toml";
        std::ofstream(file) << (allow ? "[project]\nallow_outside = true\n" : "")
                            << (allow && std::string_view(key.section) == "[project]\n"
                                    ? ""
                                    : key.section)
                            << key.key << " = \"" << path << "\"\n"
                            << key.after;
        return file;
    }
    static int lines(const std::string& text) {
        return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
    }

    fovea::testing::TempDir dir_{"paths_test"};
};

// "../outside/x" and "link/x" are refused at the value's line and column, and say why.
TEST_F(ProjectPaths, AnEscapeFromTheFolderIsRefusedWhereItWasWritten) {
    for (const PathKey& key : path_keys()) {
        for (const std::string via : {"../outside/", "link/", "sub/../../outside/"}) {
            const std::string path = via + key.target;
            SCOPED_TRACE(std::string(key.section) + key.key + " = " + path);
            const auto p = load_project(write(key, path));
            ASSERT_FALSE(p);
            const std::string expected =
                via == "link/" ? "through a symbolic link" : "through '..'";
            bool found = false;
            for (const models::Diagnostic& d : p.error().items()) {
                if (d.message.find("leads out of the project's folder") == std::string::npos)
                    continue;
                found = true;
                EXPECT_EQ(d.line, lines(key.section) + 1);
                EXPECT_EQ(d.column, static_cast<int>(std::string_view(key.key).size()) + 4);
                EXPECT_NE(d.message.find(expected), std::string::npos) << d.message;
                EXPECT_NE(d.message.find("allow_outside = true"), std::string::npos);
                EXPECT_EQ(d.file, (dir_ / "project" / "p.toml").string());
            }
            EXPECT_TRUE(found) << p.error().str();
        }
    }
}

// A path the file system cannot follow (here a name longer than NAME_MAX) is refused as
// well, since nothing says where it leads, with the file system's reason and not as a
// symbolic link that is not there. It is the value's only error: no "does not exist" after it.
TEST_F(ProjectPaths, APathTheFileSystemCannotFollowIsRefusedWithItsReason) {
    for (const PathKey& key : path_keys()) {
        const std::string path = std::string(300, 'n') + "/" + key.target;
        SCOPED_TRACE(std::string(key.section) + key.key);
        const auto p = load_project(write(key, path));
        ASSERT_FALSE(p);
        bool found = false;
        const auto on_its_line = std::count_if(
            p.error().items().begin(), p.error().items().end(),
            [&](const models::Diagnostic& d) { return d.line == lines(key.section) + 1; });
        EXPECT_EQ(on_its_line, 1) << p.error().str();
        for (const models::Diagnostic& d : p.error().items()) {
            if (d.message.find("cannot be checked to stay in the project's folder") ==
                std::string::npos)
                continue;
            found = true;
            EXPECT_EQ(d.line, lines(key.section) + 1);
            EXPECT_NE(d.message.find("(which cannot be followed on disk: File name too long)"),
                      std::string::npos)
                << d.message;
            EXPECT_EQ(d.message.find("symbolic link"), std::string::npos) << d.message;
        }
        EXPECT_TRUE(found) << p.error().str();
    }
}

// The same files named by an absolute path load: the user wrote where they are.
TEST_F(ProjectPaths, AnAbsolutePathOutsideIsTakenAsWritten) {
    for (const PathKey& key : path_keys()) {
        const fs::path target = dir_ / "outside" / key.target;
        SCOPED_TRACE(std::string(key.section) + key.key + " = " + target.string());
        const auto p = load_project(write(key, target.string()));
        EXPECT_TRUE(p) << p.error().str();
    }
}

// allow_outside = true lets the relative forms through, resolved against the folder.
TEST_F(ProjectPaths, AllowOutsideTakesRelativePathsOutOfTheFolder) {
    for (const PathKey& key : path_keys()) {
        for (const std::string via : {"../outside/", "link/"}) {
            SCOPED_TRACE(std::string(key.section) + key.key + " = " + via + key.target);
            const auto p = load_project(write(key, via + key.target, true));
            ASSERT_TRUE(p) << p.error().str();
            EXPECT_TRUE(p->allow_outside);
        }
    }
}

// Inside the folder, and in a folder below it, nothing changes.
TEST_F(ProjectPaths, PathsInsideTheFolderLoadAsBefore) {
    fs::create_directories(dir_ / "project" / "sub");
    for (const PathKey& key : path_keys()) {
        SCOPED_TRACE(std::string(key.section) + key.key);
        EXPECT_TRUE(load_project(write(key, key.target)));
        EXPECT_TRUE(load_project(write(key, std::string("sub/../") + key.target)));
    }
}

// The writer keeps to the loader's rule: a path out of the folder of the file it writes
// is written absolute, unless the project allows relative paths out of it.
TEST_F(ProjectPaths, TheWriterWritesAPathOutOfTheFolderAbsolute) {
    const PathKey& dbc = path_keys()[4];
    const fs::path target = dir_ / "outside" / "a.dbc";
    auto p = load_project(write(dbc, target.string()));
    ASSERT_TRUE(p) << p.error().str();
    EXPECT_NE(write_project(*p, dir_ / "project").find("dbc = \"" + target.string() + "\""),
              std::string::npos);
    p->allow_outside = true;
    const std::string allowed = write_project(*p, dir_ / "project");
    EXPECT_NE(allowed.find("dbc = \"../outside/a.dbc\""), std::string::npos) << allowed;
    EXPECT_NE(allowed.find("allow_outside = true"), std::string::npos) << allowed;
}

// An absolute path is taken as written, '..' and all, and the writer gives it back so:
// normalised, "/x/link/../a.dbc" would name another file when link leads elsewhere (found
// by the project fuzz harness: the writer did not give the project back).
TEST_F(ProjectPaths, TheWriterGivesBackAnAbsolutePathWithDotDotAsWritten) {
    const PathKey& dbc = path_keys()[4];
    fs::create_directories(dir_ / "elsewhere" / "deeper");
    fs::copy_file(dir_ / "outside" / "a.dbc", dir_ / "elsewhere" / "a.dbc");
    fs::create_directory_symlink(dir_ / "elsewhere" / "deeper", dir_ / "outside" / "link");
    const std::string written = (dir_ / "outside" / "link" / ".." / "a.dbc").generic_string();
    auto p = load_project(write(dbc, written));
    ASSERT_TRUE(p) << p.error().str();
    const std::string text = write_project(*p, dir_ / "project");
    EXPECT_NE(text.find("dbc = \"" + written + "\""), std::string::npos) << text;
}

// allow_outside must be a boolean, like every switch of [project].
TEST_F(ProjectPaths, AllowOutsideIsABoolean) {
    const fs::path file = dir_ / "project" / "p.toml";
    std::ofstream(file) << "[project]\nallow_outside = \"yes\"\n[record]\ndir = \"../outside\"\n";
    const auto p = load_project(file);
    ASSERT_FALSE(p);
    EXPECT_NE(p.error().str().find("allow_outside"), std::string::npos) << p.error().str();
    EXPECT_NE(p.error().str().find("leads out of the project's folder"), std::string::npos);
}

}  // namespace
}  // namespace fovea::runtime
