#pragma once
// Slurm job arrays for campaigns and calibrations (`--executor slurm`): writes a batch script
// under OUT/slurm/, submits the tasks that have not finished yet with `sbatch --array`, waits
// while reporting progress, and reports every failed task with its id and log file.
//
// A task is finished when OUT/slurm/status/<name>-<id>.rc holds 0 (the script writes the
// command's exit code there, through a rename); a rerun therefore resubmits only the missing
// or failed tasks. Slurm is driven through its command-line tools (sbatch, squeue), as a user
// would; there is no C API in Debian's slurm-wlm that is meant for clients.
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace preylab::sim {

struct SlurmOptions {
  int tasks = 0;           // array size (0 = the caller's default)
  std::string partition;   // --partition
  std::string time;        // --time, e.g. "0:30:00"
  std::string extra_args;  // passed to sbatch as they are, split at white space
  double poll_s = 1.0;     // squeue polling period
};

struct ArrayJob {
  std::string name;                  // file-name stem: "simulate", "g03-b001"
  std::filesystem::path slurm_dir;   // OUT/slurm
  std::vector<std::string> command;  // argv of one task; "{task}" is replaced by the task id
  int tasks = 1;                     // ids 1..tasks
  int cpus_per_task = 1;
};

struct FailedTask {
  int id = 0;
  std::string reason;  // "exit code 3", "no exit code (TIMEOUT)", ...
  std::filesystem::path log;
};

struct ArrayOutcome {
  std::vector<int> submitted;  // task ids submitted this time (empty: all were done)
  std::string job_id;
  std::vector<FailedTask> failed;
  double wall_s = 0.0;    // submit to last task seen finished
  double submit_s = 0.0;  // time sbatch took
};

// Task ids without a successful status file.
[[nodiscard]] std::vector<int> unfinished_tasks(const ArrayJob& job);

// Thrown when SIGINT or SIGTERM (Ctrl-C) arrives while waiting: the array's tasks run under
// slurmd, outside this process group, so they would go on without us; they have been cancelled
// with scancel before this is thrown. Finished tasks keep their status files, so rerunning the
// same command resubmits only the others.
class JobArrayInterrupted : public std::runtime_error {
 public:
  JobArrayInterrupted(const std::string& message, int signal)
      : std::runtime_error(message), signal_number(signal) {}
  int signal_number;  // SIGINT or SIGTERM
};

// Writes the script, submits the unfinished tasks and waits for them. `progress(done, total)`
// is called about every poll. Throws std::runtime_error when sbatch cannot be run or refuses, and
// JobArrayInterrupted (after scancel) on SIGINT or SIGTERM during the wait.
[[nodiscard]] ArrayOutcome run_array_job(
    const ArrayJob& job, const SlurmOptions& options,
    const std::function<void(int done, int total)>& progress = {});

// Quotes one word for a POSIX shell.
[[nodiscard]] std::string shell_quote(const std::string& word);

// The path of the running executable (/proc/self/exe), for the tasks' command line.
[[nodiscard]] std::string self_executable();

// "1-3,5,8-9"
[[nodiscard]] std::string array_spec(const std::vector<int>& ids);

}  // namespace preylab::sim
