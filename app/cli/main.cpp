// `preylab`: the command-line front end. Data go to stdout or --out, logs to stderr.
#include <CLI/CLI.hpp>

#include <iostream>

#include "app/cli/commands.hpp"
#include "app/cli/help.hpp"
#include "preylab/version.hpp"

int main(int argc, char** argv) {
  using namespace preylab::app;
  CLI::App app{
      "preylab: import robot and simulator logs of foraging experiments, compare learning "
      "strategies (Friedman, paired permutation tests with Holm) and validate a simulator "
      "against real robots.\n\n"
      "Exit codes: 0 ok, 1 usage error, 2 input rejected, 3 internal error, 4 `validate "
      "--fail-on` and the overall verdict is at least that bad, 130 (143) Ctrl-C (SIGTERM) while "
      "waiting for a Slurm job array (the array is cancelled).",
      "preylab"};
  app.footer(
      "`preylab help COMMAND` or `preylab COMMAND --help` describes one command; "
      "`man preylab-COMMAND` gives the same as a manual page.");
  app.set_version_flag("--version", std::string("preylab ") + preylab::kVersion + " (git " +
                                        preylab::kGitHash + ")");
  use_wrapping_help(app);  // before any subcommand: each copies the formatter when added
  app.require_subcommand(1);
  add_import_commands(app);
  add_study_commands(app);
  add_stats_commands(app);
  add_sim_commands(app);
  add_analysis_commands(app);
  add_plan_commands(app);
  add_calibrate_commands(app);
  add_help_command(app);
  // CLI11 alone would answer `preylab foo` with "A subcommand is required".
  if (const auto message =
          unknown_command_message(app, std::vector<std::string>(argv + 1, argv + argc))) {
    std::cerr << "preylab: " << *message << '\n';
    return kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  } catch (const CommandFailure& e) {
    std::cerr << "preylab: " << e.what() << '\n';
    return e.exit_code();
  } catch (const std::exception& e) {
    std::cerr << "preylab: internal error: " << e.what() << '\n';
    return kExitInternal;
  }
  return kExitOk;
}
