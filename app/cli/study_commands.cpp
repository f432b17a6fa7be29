#include <CLI/CLI.hpp>

#include "app/cli/commands.hpp"

namespace preylab::app {

void add_study_commands(CLI::App& /*app*/) {}

}  // namespace preylab::app
