#include "runtime/app/cli.h"

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "runtime/app/commands.h"

namespace fovea::runtime::app {

const std::string_view kExitCodes =
    "exit codes:\n"
    "  0  success\n"
    "  1  input errors (a project, log or file that cannot be used)\n"
    "  2  usage errors (unknown option, missing argument, bad value)\n"
    "  3  a run or replay whose alarms differ from --expect-alarms";

namespace {

// "PROJECT", "FILE...", "[LOG...]", "--out PNG": how an option shows in a synopsis.
std::string argument(const CLI::Option& option) {
    std::string text = option.get_positional()
                           ? option.get_name()
                           : option.get_name() + " " + std::string(option.get_type_name());
    if (option.get_expected_max() > 1) text += "...";
    return option.get_required() ? text : "[" + text + "]";
}

bool listed(const CLI::App& command, const CLI::Option* option) {
    return option != command.get_help_ptr() && option != command.get_version_ptr() &&
           !option->get_group().empty();
}

// "render PROJECT --out PNG [OPTIONS]": the command's arguments and required options,
// from its declaration.
std::string synopsis(const CLI::App& command) {
    std::string positionals, required;
    bool optional = false;
    for (const CLI::Option* option : command.get_options()) {
        if (!listed(command, option)) continue;
        if (option->get_positional())
            positionals += " " + argument(*option);
        else if (option->get_required())
            required += " " + argument(*option);
        else
            optional = true;
    }
    // Options in a group (exactly one of --dbc and --frames, say) are options too.
    optional =
        optional ||
        !command.get_subcommands([](const CLI::App* g) { return g->get_name().empty(); }).empty();
    return command.get_name() + positionals + required + (optional ? " [OPTIONS]" : "");
}

// Words joined into lines of at most `width` columns; lines that start with a space (the
// commands of an example) stay as they are.
std::string wrap(const std::string& text, std::size_t width) {
    std::string out;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
        if (line.size() <= width || line.starts_with(" ")) {
            out += line + "\n";
            continue;
        }
        std::istringstream words(line);
        std::size_t column = 0;
        for (std::string word; words >> word; column += word.size()) {
            if (column > 0 && column + 1 + word.size() > width) {
                out += "\n";
                column = 0;
            }
            if (column > 0) out += ' ', ++column;
            out += word;
        }
        out += "\n";
    }
    if (!text.ends_with("\n") && !out.empty()) out.pop_back();
    return out;
}

constexpr std::size_t kHelpWidth = 100;

// Lists each command by its synopsis, so `fovea --help` shows what it takes, and wraps
// the help's text to the terminal's usual width.
class FoveaFormatter final : public CLI::Formatter {
  public:
    FoveaFormatter() {
        label("Usage", "usage");
        label("Positionals", "Arguments");
        column_width(34);
    }
    std::string make_subcommand(const CLI::App* command) const override {
        std::stringstream out;
        CLI::detail::format_help(out, synopsis(*command), wrapped(command->get_description()),
                                 column_width_);
        return out.str();
    }
    std::string make_usage(const CLI::App* command, std::string name) const override {
        if (!command->get_parent()) return "usage: " + name + " [COMMAND] [OPTIONS]\n";
        return "usage: fovea " + synopsis(*command) + "\n";
    }
    // Arguments show their name only; the usage line says which are optional.
    std::string make_option_opts(const CLI::Option* option) const override {
        if (option->get_positional()) return option->get_expected_max() > 1 ? " ..." : "";
        return CLI::Formatter::make_option_opts(option);
    }
    std::string make_option_desc(const CLI::Option* option) const override {
        return wrapped(option->get_description());
    }
    std::string make_description(const CLI::App* command) const override {
        return wrap(command->get_description(), kHelpWidth) + "\n\n";
    }
    std::string make_footer(const CLI::App* command) const override {
        return command->get_footer().empty() ? "" : wrap(command->get_footer(), kHelpWidth) + "\n";
    }

  private:
    std::string wrapped(const std::string& description) const {
        return wrap(description, kHelpWidth - column_width_);
    }
};

// CLI11's messages, worded as the rest of fovea's: validators (cli_values.h) write
// theirs to follow the option's name, which CLI11 puts in front with a colon.
std::string usage_message(const CLI::ParseError& e, const CLI::App& where) {
    std::string message = e.what();
    if (dynamic_cast<const CLI::ValidationError*>(&e) && message.starts_with("--"))
        if (const auto colon = message.find(": "); colon != std::string::npos)
            message.replace(colon, 2, " ");
    if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) && message.ends_with(" missing"))
        message = message.substr(0, message.find(':')) + " needs a value";
    if (dynamic_cast<const CLI::ExtrasError*>(&e) && !where.remaining().empty()) {
        const std::string extra = where.remaining().front();
        if (extra.starts_with("-"))
            message = "unknown option " + extra;
        else if (!where.get_parent())
            message = fmt::format("unknown command '{}'", extra);
        else
            message = fmt::format("unexpected argument '{}'", extra);
    }
    return message;
}

int print_usage(const CLI::App& where, std::string_view message) {
    const bool top = !where.get_parent();
    fmt::print(stderr, "fovea{}{}: {}\nusage: fovea {} (`fovea {}--help` describes {})\n",
               top ? "" : " ", top ? "" : where.get_name(), message,
               top ? "[COMMAND] [OPTIONS]" : synopsis(where), top ? "" : where.get_name() + " ",
               top ? "the commands" : "the options");
    return kUsageError;
}

}  // namespace

int usage_error(const CLI::App& command, std::string_view message) {
    return print_usage(command, message);
}

void print_error(std::string_view command, const models::Diagnostic& error) {
    std::string where;
    if (!error.file.empty())
        where = error.line > 0 ? fmt::format("{}:{}: ", error.file, error.line) : error.file + ": ";
    fmt::print(stderr, "{}: {}{}\n", command, where, error.message);
}

int run_command_line(int argc, char** argv) {
    CLI::App fovea(
        "fovea " FOVEA_VERSION
        " - focus+context process monitor\n\n"
        "Without a command, fovea opens the bundled demo project (in the console without a "
        "display).",
        "fovea");
    // Set before the commands are declared: they inherit these.
    fovea.formatter(std::make_shared<FoveaFormatter>());
    fovea.group("Commands");
    // A repeated option takes its last value, as it always has.
    fovea.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    fovea.set_version_flag("--version", "fovea " FOVEA_VERSION);
    const std::vector<Command> commands = {
        declare_open(fovea, argv),    declare_new(fovea),          declare_check(fovea),
        declare_run(fovea),           declare_decode(fovea),       declare_convert(fovea),
        declare_index(fovea),         declare_sim(fovea),          declare_volume(fovea),
        declare_render(fovea, argv),  declare_replay(fovea, argv), declare_edge(fovea),
        declare_explore(fovea, argv),
    };
    CLI::App* help = fovea.add_subcommand("help", "this text")->group("");
    fovea.require_subcommand(0, 1);
    fovea.footer("`fovea COMMAND --help` describes a command.\n\n" + std::string(kExitCodes));
    try {
        fovea.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        fmt::print("{}", fovea.help());
        return kOk;
    } catch (const CLI::CallForVersion& e) {
        fmt::print("{}\n", e.what());
        return kOk;
    } catch (const CLI::ParseError& e) {
        const auto selected = fovea.get_subcommands();
        const CLI::App& where = selected.empty() ? fovea : *selected.front();
        return print_usage(where, usage_message(e, where));
    }
    if (help->parsed()) {  // the program's help, not the help command's
        fmt::print("{}",
                   fovea.get_formatter()->make_help(&fovea, "fovea", CLI::AppFormatMode::Normal));
        return kOk;
    }
    for (const Command& command : commands)
        if (command.declaration->parsed()) return command.run();
    return open_demo(argv);
}

std::string demo_project_path() {
    if (const char* env = std::getenv("FOVEA_DEMO_PROJECT")) return env;
    std::error_code ec;
    const auto exe = std::filesystem::canonical("/proc/self/exe", ec);
    if (!ec) {
        const auto installed = exe.parent_path().parent_path() / "share/fovea/demo/demo.toml";
        if (std::filesystem::exists(installed)) return installed.string();
    }
    return FOVEA_SOURCE_DIR "/models/demo/demo.toml";
}

}  // namespace fovea::runtime::app
