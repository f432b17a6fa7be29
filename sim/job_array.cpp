#include "sim/job_array.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <sys/wait.h>

#include "core/files.hpp"
#include "parsers/load_inputs.hpp"

namespace preylab::sim {

namespace fs = std::filesystem;

namespace {

fs::path status_file(const ArrayJob& job, int id) {
  return job.slurm_dir / "status" / (job.name + "-" + std::to_string(id) + ".rc");
}

fs::path log_file(const ArrayJob& job, int id) {
  return job.slurm_dir / "logs" / (job.name + "-" + std::to_string(id) + ".log");
}

// Exit code recorded by the task, or -1 when there is none.
int recorded_exit_code(const ArrayJob& job, int id) {
  std::ifstream in(status_file(job, id));
  int code = -1;
  if (in >> code)
    return code;
  return -1;
}

// Runs a shell command, returns (exit status, stdout).
std::pair<int, std::string> run_capture(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr)
    return {-1, "cannot start: " + command};
  std::string output;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0)
    output.append(buffer, n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

std::string trim(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ' || text.back() == '\r'))
    text.pop_back();
  return text;
}

void write_script(const ArrayJob& job, const SlurmOptions& options, const fs::path& script) {
  std::ostringstream text;
  const std::string slurm_dir = fs::absolute(job.slurm_dir).string();
  text << "#!/bin/bash\n"
       << "# Written by preylab: one task of the job array '" << job.name << "'.\n"
       << "#SBATCH --job-name=preylab-" << job.name << '\n'
       << "#SBATCH --output=" << slurm_dir << "/logs/" << job.name << "-%a.log\n"
       << "#SBATCH --cpus-per-task=" << job.cpus_per_task << '\n'
       << "#SBATCH --ntasks=1\n";
  if (!options.partition.empty())
    text << "#SBATCH --partition=" << options.partition << '\n';
  if (!options.time.empty())
    text << "#SBATCH --time=" << options.time << '\n';
  text << "set -u\n"
       << "task=\"$SLURM_ARRAY_TASK_ID\"\n"
       << "status=" << shell_quote(slurm_dir + "/status/" + job.name) << "-\"$task\".rc\n"
       << "rm -f \"$status\"\n"
       << "cd " << shell_quote(fs::current_path().string()) << " || exit 1\n";
  for (std::size_t i = 0; i < job.command.size(); ++i) {
    std::string word = job.command[i];
    const auto at = word.find("{task}");
    if (at != std::string::npos) {
      text << shell_quote(word.substr(0, at)) << "\"$task\"" << shell_quote(word.substr(at + 6));
    } else {
      text << shell_quote(word);
    }
    text << (i + 1 < job.command.size() ? " \\\n  " : "\n");
  }
  text << "code=$?\n"
       << "echo \"$code\" > \"$status.partial\" && mv \"$status.partial\" \"$status\"\n"
       << "exit \"$code\"\n";
  core::write_file_atomically(script, text.str());
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
}

// Set by SIGINT/SIGTERM while an array is waited for (a signal handler may only store to a
// volatile sig_atomic_t).
volatile std::sig_atomic_t interrupt_signal = 0;

extern "C" void note_interrupt(int signal_number) {
  interrupt_signal = signal_number;
}

// Catches SIGINT and SIGTERM for as long as it lives, so the wait can cancel the array before the
// command ends; the previous handlers come back afterwards.
class InterruptCatcher {
 public:
  InterruptCatcher() {
    interrupt_signal = 0;
    struct sigaction action {};
    action.sa_handler = note_interrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
    // A signal the command was started ignoring (nohup, a shell's background job) stays ignored,
    // as the shell conventions ask.
    if (old_int_.sa_handler == SIG_IGN)
      sigaction(SIGINT, &old_int_, nullptr);
    if (old_term_.sa_handler == SIG_IGN)
      sigaction(SIGTERM, &old_term_, nullptr);
  }
  ~InterruptCatcher() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptCatcher(const InterruptCatcher&) = delete;
  InterruptCatcher& operator=(const InterruptCatcher&) = delete;
  [[nodiscard]] static bool interrupted() { return interrupt_signal != 0; }
  [[nodiscard]] static int signal_number() { return static_cast<int>(interrupt_signal); }

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

std::vector<std::string> split_words(const std::string& text) {
  std::vector<std::string> words;
  std::istringstream in(text);
  std::string word;
  while (in >> word)
    words.push_back(word);
  return words;
}

}  // namespace

std::string shell_quote(const std::string& word) {
  if (word.empty())
    return "''";
  std::string out = "'";
  for (char c : word) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

std::string self_executable() {
  std::error_code error;
  const fs::path path = fs::read_symlink("/proc/self/exe", error);
  return error ? std::string("preylab") : path.string();
}

std::string array_spec(const std::vector<int>& ids) {
  std::string spec;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1)
      ++j;
    if (!spec.empty())
      spec += ',';
    spec += std::to_string(ids[i]);
    if (j > i)
      spec += "-" + std::to_string(ids[j]);
    i = j + 1;
  }
  return spec;
}

std::vector<int> unfinished_tasks(const ArrayJob& job) {
  std::vector<int> ids;
  for (int id = 1; id <= job.tasks; ++id) {
    if (recorded_exit_code(job, id) != 0)
      ids.push_back(id);
  }
  return ids;
}

namespace {

// Slurm states in which a task may still run (squeue -t all).
bool live_state(const std::string& state) {
  static const std::set<std::string> live = {
      "PENDING",  "RUNNING",   "CONFIGURING", "COMPLETING",   "SUSPENDED",  "REQUEUED",
      "RESIZING", "SIGNALING", "STAGE_OUT",   "REQUEUE_HOLD", "REQUEUE_FED"};
  return live.count(state) > 0;
}

// The job's work folder (logs, status, the not-input marker) and its batch script, with the
// status files of the tasks to run again removed; returns the script's path.
fs::path prepare_work_folder(const ArrayJob& job, const SlurmOptions& options,
                             const std::vector<int>& submitted) {
  fs::create_directories(job.slurm_dir / "logs");
  fs::create_directories(job.slurm_dir / "status");
  // Marks the folder as the executor's, so `preylab import OUT` skips it.
  core::write_file_atomically(
      job.slurm_dir / parsers::kNotInputMarker,
      "Slurm job-array work folder of preylab; not input for preylab import.\n");
  fs::path script = job.slurm_dir / (job.name + ".sh");
  write_script(job, options, script);
  for (int id : submitted)
    fs::remove(status_file(job, id));
  return script;
}

// sbatch's job id of the array of `submitted` tasks; throws with its output when it fails.
std::string submit_array(const fs::path& script, const SlurmOptions& options,
                         const std::vector<int>& submitted) {
  std::string command = "sbatch --parsable --array=" + array_spec(submitted);
  for (const std::string& word : split_words(options.extra_args))
    command += " " + shell_quote(word);
  command += " " + shell_quote(fs::absolute(script).string());
  const auto [code, output] = run_capture(command);
  if (code != 0) {
    throw std::runtime_error("sbatch failed (exit " + std::to_string(code) + "): " + trim(output) +
                             "; command: " + command);
  }
  // --parsable prints "jobid" or "jobid;cluster".
  std::string job_id = trim(output);
  if (const auto semicolon = job_id.find(';'); semicolon != std::string::npos)
    job_id.resize(semicolon);
  if (const auto newline = job_id.rfind('\n'); newline != std::string::npos)
    job_id = job_id.substr(newline + 1);
  return job_id;
}

// Ctrl-C (or SIGTERM) while waiting: cancels the job with scancel and throws, naming how.
[[noreturn]] void cancel_interrupted(const std::string& job_id) {
  const auto [code, output] = run_capture("scancel " + shell_quote(job_id));
  throw JobArrayInterrupted(
      "interrupted: " +
          (code == 0 ? "cancelled Slurm job " + job_id + " (scancel)"
                     : "scancel " + job_id + " failed (" + trim(output) + "): cancel it by hand") +
          "; rerun the same command to resubmit only the unfinished tasks",
      InterruptCatcher::signal_number());
}

// One squeue poll: whether a task of the job may still run, each listed task's state into
// last_state; an squeue failure counts as alive for up to 30 polls in a row (unknown_polls).
bool poll_alive(const std::string& job_id, std::map<int, std::string>& last_state,
                int& unknown_polls) {
  const auto [code, output] =
      run_capture("squeue -h -t all -j " + shell_quote(job_id) + " -o '%K %T'");
  if (code != 0)
    return ++unknown_polls < 30;  // squeue hiccup: try again
  unknown_polls = 0;
  bool alive = false;
  std::istringstream lines(output);
  std::string task, state;
  while (lines >> task >> state) {
    alive = alive || live_state(state);
    try {
      last_state[std::stoi(task)] = state;
    } catch (const std::exception&) {
      // "[1-4%2]": a pending range; its state applies to tasks not listed yet
    }
  }
  return alive;
}

// The tasks of `submitted` that have recorded an exit code.
int tasks_done(const ArrayJob& job, const std::vector<int>& submitted) {
  int done = 0;
  for (int id : submitted)
    done += recorded_exit_code(job, id) >= 0 ? 1 : 0;
  return done;
}

// Waits until every submitted task has recorded its exit code or squeue lists none of them in a
// live state, polling every options.poll_s seconds; returns each task's last state seen.
std::map<int, std::string> wait_for_array(const ArrayJob& job, const SlurmOptions& options,
                                          const std::string& job_id,
                                          const std::vector<int>& submitted,
                                          const std::function<void(int, int)>& progress) {
  const int total = static_cast<int>(submitted.size());
  std::map<int, std::string> last_state;
  int unknown_polls = 0;
  const InterruptCatcher catcher;
  for (;;) {
    if (InterruptCatcher::interrupted())
      cancel_interrupted(job_id);
    const int done = tasks_done(job, submitted);
    if (progress)
      progress(done, total);
    const bool alive = poll_alive(job_id, last_state, unknown_polls);
    if (done == total || !alive)
      break;
    // Sleep in slices, so Ctrl-C is answered within 0.1 s.
    const auto wake =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(options.poll_s);
    while (!InterruptCatcher::interrupted() && std::chrono::steady_clock::now() < wake)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return last_state;
}

// A task renames its status file into place before its batch script exits, and Slurm lists a
// task as ended only after that, so on one machine the file is there by now (the failures once
// blamed on a late file were tasks that had really failed: see core/files.hpp). On a cluster
// this process reads OUT over a shared file system whose client may cache the folder's listing
// for some seconds (NFS attribute caching), so a file another node just renamed can still look
// missing here: wait up to 10 s for it before calling a task failed. The wait ends as soon as
// every file is seen; only a task that ended without writing one (time limit, cancel) pays it.
void wait_for_status_files(const ArrayJob& job, const std::vector<int>& submitted) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    if (tasks_done(job, submitted) == static_cast<int>(submitted.size()))
      return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

// The submitted tasks that did not exit 0, each with its log and why: its exit code, or the
// last state squeue showed when it wrote none.
std::vector<FailedTask> failed_tasks(const ArrayJob& job, const std::vector<int>& submitted,
                                     const std::map<int, std::string>& last_state) {
  std::vector<FailedTask> failed;
  for (int id : submitted) {
    const int task_code = recorded_exit_code(job, id);
    if (task_code == 0)
      continue;
    FailedTask task;
    task.id = id;
    task.log = log_file(job, id);
    if (task_code > 0) {
      task.reason = "exit code " + std::to_string(task_code);
    } else {
      const auto state = last_state.find(id);
      task.reason = "ended without an exit code" +
                    (state != last_state.end() ? " (" + state->second + ")" : std::string());
    }
    failed.push_back(task);
  }
  return failed;
}

}  // namespace

ArrayOutcome run_array_job(const ArrayJob& job, const SlurmOptions& options,
                           const std::function<void(int, int)>& progress) {
  ArrayOutcome outcome;
  outcome.submitted = unfinished_tasks(job);
  if (outcome.submitted.empty())
    return outcome;
  const fs::path script = prepare_work_folder(job, options, outcome.submitted);
  const auto start = std::chrono::steady_clock::now();
  outcome.job_id = submit_array(script, options, outcome.submitted);
  outcome.submit_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::map<int, std::string> last_state =
      wait_for_array(job, options, outcome.job_id, outcome.submitted, progress);
  wait_for_status_files(job, outcome.submitted);
  outcome.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.failed = failed_tasks(job, outcome.submitted, last_state);
  return outcome;
}

}  // namespace preylab::sim
