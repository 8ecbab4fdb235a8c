#include "runtime/app/cli.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

namespace fovea::runtime::app {

std::optional<std::string> CommandLine::value(std::string_view option) const {
    const auto it = options.find(option);
    if (it == options.end() || it->second.empty()) return std::nullopt;
    return it->second.back();
}

std::vector<std::string> CommandLine::values(std::string_view option) const {
    const auto it = options.find(option);
    return it == options.end() ? std::vector<std::string>{} : it->second;
}

void print_usage_error(const CommandSpec& spec, std::string_view message) {
    fmt::print(stderr, "fovea {}: {}\nusage: {}\n", spec.name, message, spec.usage);
}

std::optional<CommandLine> parse_command_line(std::span<char* const> args,
                                              const CommandSpec& spec) {
    CommandLine cl;
    auto contains = [](const std::vector<std::string_view>& v, std::string_view s) {
        return std::find(v.begin(), v.end(), s) != v.end();
    };
    for (std::size_t i = 0; i < args.size(); ++i) {
        std::string_view arg = args[i];
        if (arg == "--help" || arg == "-h") {
            cl.flags.emplace("help");
            continue;
        }
        if (arg.size() > 2 && arg.starts_with("--")) {
            std::string key(arg.substr(2));
            std::optional<std::string> inline_value;
            if (const auto eq = key.find('='); eq != std::string::npos) {
                inline_value = key.substr(eq + 1);
                key.resize(eq);
            }
            if (contains(spec.flags, key) && !inline_value) {
                cl.flags.insert(key);
            } else if (contains(spec.value_options, key)) {
                if (!inline_value && i + 1 >= args.size()) {
                    print_usage_error(spec, fmt::format("--{} needs a value", key));
                    return std::nullopt;
                }
                cl.options[key].push_back(inline_value ? *inline_value : std::string(args[++i]));
            } else {
                print_usage_error(spec, fmt::format("unknown option --{}", key));
                return std::nullopt;
            }
            continue;
        }
        cl.positional.emplace_back(arg);
    }
    return cl;
}

std::string demo_project_path(const char* argv0) {
    if (const char* env = std::getenv("FOVEA_DEMO_PROJECT")) return env;
    std::error_code ec;
    const auto exe = std::filesystem::canonical("/proc/self/exe", ec);
    if (!ec) {
        const auto installed = exe.parent_path().parent_path() / "share/fovea/demo/demo.toml";
        if (std::filesystem::exists(installed)) return installed.string();
    }
    (void)argv0;
    return FOVEA_SOURCE_DIR "/models/demo/demo.toml";
}

}  // namespace fovea::runtime::app
