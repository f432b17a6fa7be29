// `preylab`: the command-line front end. Data go to stdout or --out, logs to stderr.
#include <CLI/CLI.hpp>

#include <iostream>

#include "app/cli/commands.hpp"
#include "preylab/version.hpp"

int main(int argc, char** argv) {
  using namespace preylab::app;
  CLI::App app{
      "preylab: import robot and simulator logs of foraging experiments, compare learning\n"
      "strategies (Friedman, paired permutation tests with Holm) and validate a simulator\n"
      "against real robots.\n\n"
      "Exit codes: 0 ok, 1 usage error, 2 input rejected, 3 internal error, 4 `validate\n"
      "--fail-on` and the overall verdict is at least that bad."};
  app.set_version_flag("--version", std::string("preylab ") + preylab::kVersion + " (git " +
                                        preylab::kGitHash + ")");
  app.require_subcommand(1);
  add_study_commands(app);
  add_stats_commands(app);
  add_sim_commands(app);
  add_analysis_commands(app);
  add_calibrate_commands(app);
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
