#include <CLI/CLI.hpp>

#include "app/cli/commands.hpp"

namespace preylab::app {

void add_sim_commands(CLI::App& /*app*/) {}

}  // namespace preylab::app
