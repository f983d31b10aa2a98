// The wetcloth commands in one table: each one's word, its one-line summary, how it adds its
// options and how it runs. The table makes the CLI11 subcommands (and so --help's list) and the
// command list of the unknown-command message: adding a command is one entry in make_commands.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace wc::app {

struct Command {
    const char* name;
    const char* summary;                         // --help's line for it
    std::function<void(CLI::App&)> add_options;  // onto its subcommand, bound to options the entry owns
    std::function<int()> run;                    // once parsed: the exit code
};

// Every command, in --help's order, each with options of its own.
std::vector<Command> make_commands();

// One subcommand of app per command, in order, with its options; returns them in that order.
std::vector<CLI::App*> add_subcommands(CLI::App& app, const std::vector<Command>& commands);

// Whether word names a command.
bool is_command(const std::vector<Command>& commands, const std::string& word);

// "render, animate, ...": the command words, comma-separated, in order.
std::string command_names(const std::vector<Command>& commands);

}  // namespace wc::app
