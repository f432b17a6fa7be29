#pragma once
// Help for people and for the system: `--help` wrapped to the terminal, `preylab help CMD`, an
// unknown command answered with the valid ones, and the man pages and shell completions that
// the build generates from the very same CLI11 definitions (so they can never drift apart).
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace preylab::app {

// Columns available for help text: $COLUMNS, else the terminal on stdout, else 80; kept within
// [60, 120] so a very narrow or very wide window still gives readable paragraphs.
[[nodiscard]] std::size_t help_width();

// Greedy word wrap of `text` to `width` columns; every line after the first starts with
// `indent` spaces; existing line breaks are kept, and a line that starts with spaces (a list
// item) keeps that extra indentation on its continuation lines.
[[nodiscard]] std::string wrap_text(const std::string& text, std::size_t width, std::size_t indent);

// The first sentence of a command description: the one-line summary shown in command lists
// and in a man page's NAME section.
[[nodiscard]] std::string summary_of(const std::string& description);

// Installs the wrapping formatter on `app`. Call before any subcommand is added: CLI11 copies
// the formatter into each subcommand when it is created.
void use_wrapping_help(CLI::App& app);

// `preylab help [CMD...]`, plus the build's hidden generators `help --man DIR` and
// `help --completion bash|zsh`. Call after every other command is registered.
void add_help_command(CLI::App& app);

// If argv names a command that does not exist (`preylab foo`, `preylab stats fridman`), the
// error message: what was asked, the valid commands at that level and the closest one.
[[nodiscard]] std::optional<std::string> unknown_command_message(
    const CLI::App& app, const std::vector<std::string>& args);

// Generators (also used by tests): one roff page per command, and completion scripts.
void write_man_pages(const CLI::App& app, const std::string& directory);
[[nodiscard]] std::string bash_completion(const CLI::App& app);
[[nodiscard]] std::string zsh_completion(const CLI::App& app);

}  // namespace preylab::app
