#pragma once
// The options every `preylab` command spells the same way (README, "Shared options"), the
// `-` = stdin/stdout convention for file arguments, and the one progress bar.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "core/model.hpp"
#include "core/table.hpp"
#include "parsers/load_inputs.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace preylab::app {

// --study FILE (required): an SQLite database opened and written in place, so never "-"
// (a usage error naming ./- for a file of that name).
CLI::Option* add_study_option(CLI::App& command, std::string& study,
                              const std::string& what = "Study file");

// RUN (positional, required): a run key (`preylab ls --runs`) or a part of it matching one run.
CLI::Option* add_run_argument(CLI::App& command, std::string& run);
// --format svg|png|pdf|csv and --out FILE (required; - = stdout, then --format is needed): the
// options of every command that writes one figure (histogram, timeline).
void add_figure_output_options(CLI::App& command, std::string& format, std::string& out);

// --source sim|real|both. One default everywhere: both (= every source the study holds).
inline constexpr const char* kDefaultSource = "both";
CLI::Option* add_source_option(CLI::App& command, std::string& source, const std::string& what);
// The sources a --source value selects.
[[nodiscard]] std::vector<core::RunSource> selected_sources(const std::string& source);

// --strategy A,B (repeatable, comma-separated; --strategies is the old spelling).
CLI::Option* add_strategy_option(CLI::App& command, std::vector<std::string>& strategies,
                                 const std::string& what);
// --setup 4x0.01,6x0.02 (repeatable, comma-separated; --setups is accepted too).
CLI::Option* add_setup_option(CLI::App& command, std::vector<std::string>& setups,
                              const std::string& what);
// The setups named, or a usage error listing the form expected and, when given, the valid ones.
[[nodiscard]] std::vector<core::Setup> parse_setups(const std::vector<std::string>& keys,
                                                    const std::vector<core::Setup>& known = {});
// Fails when a value is not among the valid ones, listing them. A well-formed value the study or
// the simulator does not have (a strategy, a setup) is rejected input (exit 2); a value outside
// a fixed vocabulary (a format) is a usage error (exit 1).
void require_known(const std::string& option, const std::vector<std::string>& values,
                   const std::vector<std::string>& valid, int exit_code = 2);
[[nodiscard]] std::string joined(const std::vector<std::string>& values,
                                 std::string_view separator = ", ");

// --quiet (-q), on every command: stdout is never changed (results, JSON, the report of what
// was written there); on stderr only warnings and errors remain: no progress bar, no notes, no
// "wrote FILE" lines, no timings. Every command prints its stderr notes through notes_stream.
// (Names kept stable: calibrate uses them too.)
inline constexpr const char* kQuietHelp =
    "Only warnings and errors on stderr: no progress bar, no notes, no 'wrote FILE' lines "
    "(stdout, the results, is unchanged)";
CLI::Option* add_quiet_flag(CLI::App& command, bool& quiet);
// std::cerr, or a stream that prints nothing when `quiet`: for notes, never for warnings.
[[nodiscard]] std::ostream& notes_stream(bool quiet);

// Every file argument: "-" reads stdin (at most once per command: a second "-" is a usage
// error). Returns the bytes, or fails with exit 2 naming the file.
[[nodiscard]] std::string read_input(const std::string& path);
// Every file output: "-" (or empty when `empty_is_stdout`) writes stdout; a file is written to a
// temporary name beside it and renamed into place, so a failure never leaves a partial file.
void write_output(const std::string& path, std::string_view bytes, bool empty_is_stdout = true);
// Every file a command writes inside its output folder (simulate, instances generate,
// calibrate): core::write_file_atomically, parent folders made; a failure is exit 3.
void write_folder_file(const std::filesystem::path& path, std::string_view bytes);
// The name an input read from stdin has in errors ("<stdin>:3: ...").
inline const std::string kStdinName = parsers::kStdinName;
// "-": stdin for an input, stdout for an output.
[[nodiscard]] inline bool is_stdout(const std::string& path) {
  return path == "-";
}

// An --out that names a folder (simulate, instances generate, export-raw): "-" is a usage error,
// since stdout cannot take a folder (a folder named - is ./-). `holds` says what goes in it.
void require_folder_out(const std::string& out, const std::string& holds);

// The format asked for, checked against --out's extension: `--format svg --out x.png` is a
// usage error; with no --format the extension decides (stdout needs --format).
[[nodiscard]] std::string output_format(const std::string& format, const std::string& out,
                                        const std::vector<std::string>& formats);

// "[#####.....] 120/1080 runs  11 %  elapsed 0:00:02  ETA 0:00:19" on stderr, rewritten in
// place; only when stderr is a terminal and not --quiet.
class ProgressBar {
 public:
  ProgressBar(std::string label, std::string unit, bool quiet);
  void operator()(std::size_t done, std::size_t total);
  // A new label for the next redraw (e.g. the generation a calibration is in); the elapsed time
  // and so the ETA keep counting from the bar's start.
  void set_label(std::string label) { label_ = std::move(label); }
  [[nodiscard]] bool shown() const { return enabled_; }

 private:
  std::string label_, unit_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
};
// "1:02:03" for 3723 s.
[[nodiscard]] std::string clock_text(double seconds);

// "1 histogram", "2 histograms" (core/table.hpp).
using core::count_of;

}  // namespace preylab::app
