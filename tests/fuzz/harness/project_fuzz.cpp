// libFuzzer harness for project files: any text is either refused with diagnostics or
// loaded; a loaded project must come back equal through the project writer (the loader
// checks that itself under FOVEA_CHECK_WRITER=1 and says "the project writer ..." when
// it does not), and every diagnostic names the file. The project's folder holds a small
// DBC, model and register map, so references to them lead on into their checks.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

#include "runtime/project.h"

namespace {

const std::filesystem::path& project_file() {
    static const std::filesystem::path file = [] {
        setenv("FOVEA_CHECK_WRITER", "1", 1);
        const auto dir = std::filesystem::temp_directory_path() /
                         ("fovea-project-fuzz-" + std::to_string(getpid()));
        std::filesystem::create_directories(dir);
        std::ofstream(dir / "a.dbc")
            << "VERSION \"\"\nBU_: ECU\n"
               "BO_ 256 Engine: 8 ECU\n"
               " SG_ Speed : 0|16@1+ (0.1,0) [0|6553.5] \"rpm\" Vector__XXX\n"
               " SG_ Hot : 16|1@1+ (1,0) [0|1] \"\" Vector__XXX\n";
        std::ofstream(dir / "m.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        std::ofstream(dir / "project.toml");  // there, though each input is given from memory
        return dir / "project.toml";
    }();
    return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    // The text goes to the loader as it is, not through a file: rewriting project.toml for
    // each input cost a disk write (ext4's truncate-and-rewrite flush) that held the harness
    // at 754 executions/s against 2,857 from memory (docs/reliability.md, "Fuzzing").
    // load_project() is that read plus load_project_text().
    const auto& file = project_file();
    const auto project = fovea::runtime::load_project_text(
        std::string_view(reinterpret_cast<const char*>(data), size), file);
    if (project) return 0;
    for (const auto& d : project.error().items()) {
        // The writer check's own messages (project_loader.cpp) start so; a name in the
        // file may hold the same words, which a message then quotes further on.
        const bool unnamed = d.file != file.string() && d.file.find(".dbc") == std::string::npos &&
                             d.file.find(".obj") == std::string::npos;
        if (unnamed || d.message.starts_with("the project writer wrote TOML") ||
            d.message.starts_with("the project writer does not give")) {
            std::fprintf(stderr, "project_fuzz: unexpected diagnostic: %s\n", d.str().c_str());
            std::abort();
        }
    }
    return 0;
}
