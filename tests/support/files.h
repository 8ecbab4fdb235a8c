#pragma once
// Files for tests: the test data folder, a file's whole text, and a fresh folder of the
// test's own that is removed with everything in it when the TempDir goes.

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>

#include <gtest/gtest.h>

namespace fovea::testing {

// tests/data: where ctest's FOVEA_TEST_DATA says; in a test binary run by hand, the source
// tree's copy (FOVEA_SOURCE_DIR where the test defines it, else relative to the working
// folder). Never a null getenv(), which crashed such a run before main.
inline std::filesystem::path test_data() {
    if (const char* root = std::getenv("FOVEA_TEST_DATA")) return root;
#ifdef FOVEA_SOURCE_DIR
    return std::filesystem::path(FOVEA_SOURCE_DIR) / "tests/data";
#else
    return "tests/data";
#endif
}

// The bytes of `file`; empty, and a test failure, when it cannot be read.
inline std::string read_file(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    EXPECT_TRUE(in) << "cannot read " << file;
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// <temp>/fovea_<name>_<pid>_<n>: empty when made (n counts the TempDirs of the process, so
// tests running at once never share one); removed with its contents when destroyed.
class TempDir {
  public:
    explicit TempDir(std::string_view name) {
        static std::atomic<int> made{0};
        path_ = std::filesystem::temp_directory_path() /
                ("fovea_" + std::string(name) + "_" + std::to_string(::getpid()) + "_" +
                 std::to_string(made++));
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    const std::filesystem::path& path() const { return path_; }
    operator const std::filesystem::path&() const { return path_; }
    std::filesystem::path operator/(const std::filesystem::path& p) const { return path_ / p; }
    std::string string() const { return path_.string(); }

  private:
    std::filesystem::path path_;
};

}  // namespace fovea::testing
