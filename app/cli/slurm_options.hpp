#pragma once
// The --executor and --slurm-* options shared by `simulate` and `calibrate`, and the progress
// line of a waiting job array.
#include <CLI/CLI.hpp>

#include <unistd.h>
#include <cstdio>
#include <string>

#include "app/cli/commands.hpp"
#include "sim/job_array.hpp"

namespace preylab::app {

inline void add_slurm_options(CLI::App& command, std::string& executor, sim::SlurmOptions& slurm) {
  command
      .add_option("--executor", executor,
                  "local = threads of this process; slurm = a Slurm job array (sbatch --array), "
                  "script and logs under OUT/slurm/, identical outputs")
      ->check(CLI::IsMember({"local", "slurm"}));
  command.add_option("--slurm-tasks", slurm.tasks, "Job array size (default 4)")
      ->check(CLI::Range(1, 100000));
  command.add_option("--slurm-partition", slurm.partition, "sbatch --partition");
  command.add_option("--slurm-time", slurm.time, "sbatch --time per task, e.g. 0:30:00");
  command.add_option("--slurm-args", slurm.extra_args,
                     "More sbatch arguments, passed through (split at spaces)");
}

// "slurm: job 42 (simulate): 3/8 tasks finished", rewritten in place on a terminal.
class SlurmProgress {
 public:
  SlurmProgress(std::string label, bool quiet) : label_(std::move(label)), quiet_(quiet) {}
  void operator()(int done, int total) {
    if (quiet_ || (done == last_ && total == total_))
      return;
    last_ = done;
    total_ = total;
    const bool tty = isatty(STDERR_FILENO) != 0;
    std::fprintf(stderr, "%sslurm %s: %d/%d tasks finished%s", tty ? "\r" : "", label_.c_str(),
                 done, total, tty && done < total ? " " : "\n");
    std::fflush(stderr);
  }
  // Ends a line left open on a terminal, so a message starts on a line of its own.
  void end_line() const {
    if (!quiet_ && last_ < total_ && isatty(STDERR_FILENO) != 0)
      std::fputc('\n', stderr);
  }

 private:
  std::string label_;
  bool quiet_;
  int last_ = -1, total_ = -1;
};

// Runs a job array for a command: Ctrl-C (SIGINT) or SIGTERM while waiting cancels the array and
// exits 128 + the signal (130, 143), every other failure to run it exits 3.
inline sim::ArrayOutcome run_array_job_for_command(const sim::ArrayJob& job,
                                                   const sim::SlurmOptions& slurm,
                                                   SlurmProgress& progress) {
  try {
    return sim::run_array_job(job, slurm, [&](int d, int t) { progress(d, t); });
  } catch (const sim::JobArrayInterrupted& e) {
    progress.end_line();
    throw CommandFailure(kExitInterrupted + e.signal_number, e.what());
  } catch (const std::runtime_error& e) {
    progress.end_line();
    throw CommandFailure(kExitInternal, e.what());
  }
}

}  // namespace preylab::app
