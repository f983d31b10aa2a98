// wetcloth: the command-line front end. Thin: it parses options (CLI11) and calls engine/; the
// commands are the table of apps/command_registry.cpp.
#include "apps/command_registry.h"

#include "engine/core/error.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <functional>
#include <new>
#include <string>
#include <vector>

namespace {

// Error messages quote the user's text; a newline in it must not split the one-line message.
void print_error(const std::string& message, const char* suffix = "") {
    std::string line;
    for (char c : message) line += (c == '\n' || c == '\r') ? std::string("\\n") : std::string(1, c);
    std::fprintf(stderr, "wetcloth: %s%s\n", line.c_str(), suffix);
}

// A command's failure is one line on stderr and exit code 1.
int run_reporting_errors(const std::function<int()>& run) {
    try {
        return run();
    } catch (const wc::Error& e) {
        print_error(e.what());
    } catch (const std::bad_alloc&) {
        print_error("out of memory");
    } catch (const std::exception& e) {
        print_error(e.what());
    }
    return 1;
}

// Builds the command line from the command table, parses it and runs the chosen command.
int parse_and_run(int argc, char** argv) {
    CLI::App app{"wetcloth: a CPU tile rasterizer for rain-wet cloth (Kwon, Kim, Lee).\n"
                 "Run 'wetcloth COMMAND --help' for a command's options."};
    app.require_subcommand(1);
    app.set_help_all_flag("--help-all", "Every command's options");
    const std::vector<wc::app::Command> commands = wc::app::make_commands();
    const std::vector<CLI::App*> subcommands = wc::app::add_subcommands(app, commands);

    // CLI11 reports an unknown command word only as "a subcommand is required": name it.
    if (argc > 1 && argv[1][0] != '-' && !wc::app::is_command(commands, argv[1])) {
        print_error(std::string("unknown command '") + argv[1] + "'",
                    (" (commands: " + wc::app::command_names(commands) + "; see --help)").c_str());
        return 2;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        print_error(e.what(), " (see --help)");
        return 2;
    }
    for (size_t i = 0; i < commands.size(); ++i)
        if (*subcommands[i]) return run_reporting_errors(commands[i].run);
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    // Building the command line can fail too (out of memory): the same one line, exit code 1.
    try {
        return parse_and_run(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "wetcloth: %s\n", e.what());
    } catch (...) {
        std::fputs("wetcloth: unexpected error\n", stderr);
    }
    return 1;
}
