#include "app/cli/options.hpp"

#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "app/cli/commands.hpp"
#include "core/files.hpp"

namespace preylab::app {

namespace fs = std::filesystem;

CLI::Option* add_study_option(CLI::App& command, std::string& study, const std::string& what) {
  return command.add_option("--study", study, what)
      ->required()
      ->check(
          [](const std::string& value) {
            return value == "-" ? std::string(
                                      "a study is an SQLite file opened in place, never "
                                      "stdin or stdout; give its name (./- for a file "
                                      "named -)")
                                : std::string();
          },
          "")
      ->type_name("FILE");
}

CLI::Option* add_source_option(CLI::App& command, std::string& source, const std::string& what) {
  source = kDefaultSource;
  return command
      .add_option("--source", source,
                  what + ": sim, real or both (default both: every source the study holds)")
      ->check(CLI::IsMember({"sim", "real", "both"}));
}

std::vector<core::RunSource> selected_sources(const std::string& source) {
  std::vector<core::RunSource> out;
  if (source == "sim" || source == "both")
    out.push_back(core::RunSource::sim);
  if (source == "real" || source == "both")
    out.push_back(core::RunSource::real);
  return out;
}

CLI::Option* add_run_argument(CLI::App& command, std::string& run) {
  return command
      .add_option("run", run,
                  "Run key (see `preylab ls --runs`) or a part of it that matches one run")
      ->required();
}

void add_figure_output_options(CLI::App& command, std::string& format, std::string& out) {
  command
      .add_option("--format", format,
                  "svg, png, pdf or csv (default: from --out's extension; must match it)")
      ->check(CLI::IsMember({"svg", "png", "pdf", "csv"}));
  command.add_option("--out", out, "Output file; - = stdout (then --format is needed)")->required();
}

CLI::Option* add_strategy_option(CLI::App& command, std::vector<std::string>& strategies,
                                 const std::string& what) {
  return command
      .add_option("--strategy,--strategies", strategies,
                  what + " (repeatable or comma-separated, e.g. labella,li)")
      ->delimiter(',')
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

CLI::Option* add_setup_option(CLI::App& command, std::vector<std::string>& setups,
                              const std::string& what) {
  return command
      .add_option("--setup,--setups", setups,
                  what + ", SIZExPROBABILITY (repeatable or comma-separated, e.g. 4x0.01,6x0.02)")
      ->delimiter(',')
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

std::string joined(const std::vector<std::string>& values, std::string_view separator) {
  std::string out;
  for (const auto& v : values) {
    if (!out.empty())
      out += separator;
    out += v;
  }
  return out;
}

std::vector<core::Setup> parse_setups(const std::vector<std::string>& keys,
                                      const std::vector<core::Setup>& known) {
  std::vector<std::string> valid;
  for (const auto& s : known)
    valid.push_back(s.key());
  std::vector<core::Setup> out;
  for (const auto& key : keys) {
    const auto setup = core::Setup::from_key(key);
    if (!setup) {
      throw CommandFailure(kExitUsage,
                           "--setup: expected SIZExPROBABILITY such as 4x0.01, got '" + key + "'" +
                               (valid.empty() ? "" : "; the study has " + joined(valid)));
    }
    out.push_back(*setup);
  }
  if (!known.empty()) {
    std::vector<std::string> asked;
    for (const auto& s : out)
      asked.push_back(s.key());
    require_known("--setup", asked, valid);
  }
  return out;
}

void require_known(const std::string& option, const std::vector<std::string>& values,
                   const std::vector<std::string>& valid, int exit_code) {
  for (const auto& value : values) {
    if (std::find(valid.begin(), valid.end(), value) == valid.end()) {
      throw CommandFailure(
          exit_code, option + ": unknown value '" + value + "'; valid values: " + joined(valid));
    }
  }
}

CLI::Option* add_quiet_flag(CLI::App& command, bool& quiet) {
  return command.add_flag("--quiet,-q", quiet, kQuietHelp);
}

std::ostream& notes_stream(bool quiet) {
  // A stream with no buffer fails every write and prints nothing.
  static std::ostream discard(nullptr);
  return quiet ? discard : std::cerr;
}

std::string read_input(const std::string& path) {
  if (path == "-") {
    // A second "-" would read an empty stream and look like an empty file.
    static bool stdin_taken = false;
    if (stdin_taken) {
      throw CommandFailure(kExitUsage,
                           "stdin (-) can be read only once; give the other inputs as files");
    }
    stdin_taken = true;
    std::string bytes{std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>()};
    if (std::cin.bad())
      throw CommandFailure(kExitInputRejected, "cannot read stdin");
    return bytes;
  }
  std::ifstream file(path, std::ios::binary);
  if (!file)
    throw CommandFailure(kExitInputRejected, "cannot read " + path);
  std::ostringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

void write_folder_file(const std::filesystem::path& path, std::string_view bytes) {
  try {
    core::write_file_atomically(path, bytes);
  } catch (const std::exception& e) {
    throw CommandFailure(kExitInternal, e.what());
  }
}

void write_output(const std::string& path, std::string_view bytes, bool empty_is_stdout) {
  if (path == "-" || (path.empty() && empty_is_stdout)) {
    std::cout.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::cout.flush();
    if (!std::cout)
      throw CommandFailure(kExitInternal, "writing to stdout failed");
    return;
  }
  const fs::path target(path);
  std::error_code ec;
  const auto status = fs::status(target, ec);
  if (fs::is_directory(status))
    throw CommandFailure(kExitUsage, path + " is a folder; --out wants a file name here");
  // A device or pipe (/dev/null, a FIFO) is written as it is: it cannot be renamed over.
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    std::ofstream out(target, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush())
      throw CommandFailure(kExitInputRejected, "cannot write " + path);
    return;
  }
  try {
    core::replace_file_atomically(target, bytes);
  } catch (const std::exception&) {
    throw CommandFailure(kExitInputRejected, "cannot write " + path);
  }
}

void require_folder_out(const std::string& out, const std::string& holds) {
  if (is_stdout(out)) {
    throw CommandFailure(kExitUsage, "--out: a folder (it holds " + holds +
                                         "); stdout cannot take one, give its name (./- for a "
                                         "folder named -)");
  }
}

std::string output_format(const std::string& format, const std::string& out,
                          const std::vector<std::string>& formats) {
  std::string extension;
  if (!is_stdout(out)) {
    extension = fs::path(out).extension().string();
    if (!extension.empty())
      extension.erase(0, 1);
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  }
  if (format.empty()) {
    if (extension.empty()) {
      throw CommandFailure(kExitUsage, "--format: give one of " + joined(formats) +
                                           (is_stdout(out) ? " when writing to stdout"
                                                           : " (or an --out ending in one)"));
    }
    require_known("--out's extension", {extension}, formats, kExitUsage);
    return extension;
  }
  require_known("--format", {format}, formats, kExitUsage);
  if (!extension.empty() && extension != format &&
      std::find(formats.begin(), formats.end(), extension) != formats.end()) {
    throw CommandFailure(kExitUsage, "--format " + format + " does not match --out " + out + " (." +
                                         extension + "); change one of them");
  }
  return format;
}

ProgressBar::ProgressBar(std::string label, std::string unit, bool quiet)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      enabled_(!quiet && isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::operator()(std::size_t done, std::size_t total) {
  if (!enabled_ || total == 0)
    return;
  const auto now = std::chrono::steady_clock::now();
  // At most ten redraws a second: a terminal is slow to write to.
  if (done < total && now - last_draw_ < std::chrono::milliseconds(100))
    return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = static_cast<double>(done) / static_cast<double>(total);
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kWidth - filled), '.');
  const std::string eta = done > 0 ? clock_text(elapsed / fraction - elapsed) : std::string("?");
  std::fprintf(stderr, "\r%s [%s] %zu/%zu %s %3d %%  elapsed %s  ETA %s ", label_.c_str(),
               bar.c_str(), done, total, unit_.c_str(), static_cast<int>(fraction * 100.0),
               clock_text(elapsed).c_str(), eta.c_str());
  if (done >= total)
    std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return text;
}

}  // namespace preylab::app
