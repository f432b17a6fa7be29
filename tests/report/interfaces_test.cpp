// The interfaces researchers expect (issue "Interfaces researchers expect"): exact tidy data,
// long-format stats input, stdin/stdout, --json, one option vocabulary, report folders replaced
// as a whole, errors that list the valid values. One small emulated campaign (simulate --emit
// both) is imported in the default strict mode and used by every test (ctest labels cli, qt).
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "core/table.hpp"
#include "stats/stats.hpp"

namespace fs = std::filesystem;
using preylab::testing::cli;
using preylab::testing::read_text;
using preylab::testing::run_command;
using preylab::testing::write_text;

namespace {

struct Split {
  int exit_code = -1;
  std::string out, err;
};

// stdout and stderr apart (run_command merges them).
Split run_split(const std::string& command, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const auto r = run_command("(" + command + " 2> '" + err.string() + "')");
  return Split{r.exit_code, r.output, read_text(err)};
}

preylab::core::CsvData parse(const std::string& text) {
  const auto read = preylab::core::read_csv(text);
  EXPECT_TRUE(read.ok) << read.error << "\n" << text.substr(0, 400);
  return read.data;
}

std::size_t column(const preylab::core::CsvData& csv, const std::string& name) {
  for (std::size_t i = 0; i < csv.header.size(); ++i) {
    if (csv.header[i] == name)
      return i;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

class Interfaces : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(preylab::testing::fresh_dir("preylab-interfaces"));
    const fs::path camp = *dir_ / "camp";
    // The lab profile with a run halted by a "hardware failure" one time in two, so that the
    // campaign has halted runs as well as lost records (1 % of records, sim/params/lab.toml).
    std::string lab = read_text(fs::path(PREYLAB_SOURCE_DIR) / "sim/params/lab.toml");
    const auto discard = lab.find("discard_run_probability = ");
    ASSERT_NE(discard, std::string::npos);
    lab.replace(discard, lab.find('\n', discard) - discard, "discard_run_probability = 0.5");
    write_text(*dir_ / "lab.toml", lab);
    // --strategies: the old spelling, kept as an alias of --strategy.
    const auto sim = run_command(
        cli("simulate --sizes 4 --prey-probabilities 0.01 --strategies labella,li --runs 4 "
            "--duration 3600 --emit both --threads 2 --quiet --seed 18 --lab-params " +
            (*dir_ / "lab.toml").string() + " --summary " + (*dir_ / "summary.csv").string() +
            " --out " + camp.string()));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    study_ = new std::string((*dir_ / "study.db").string());
    imported_ = new Split(run_split(cli("import --study " + *study_ + " " + camp.string()), *dir_));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete study_;
    delete imported_;
  }
  static std::string study() { return " --study " + *study_ + " "; }
  static fs::path* dir_;
  static std::string* study_;
  static Split* imported_;
};
fs::path* Interfaces::dir_ = nullptr;
std::string* Interfaces::study_ = nullptr;
Split* Interfaces::imported_ = nullptr;

// Item 5: what the lab profile produces on purpose (lost records, halted runs) are notes, so
// the tool's own output imports in the default strict mode.
TEST_F(Interfaces, OwnOutputImportsInStrictMode) {
  ASSERT_EQ(imported_->exit_code, 0) << imported_->err;
  EXPECT_EQ(imported_->err.find("warning"), std::string::npos) << imported_->err;
  EXPECT_NE(imported_->out.find("16 runs added"), std::string::npos) << imported_->out;
  // The facts are there, labelled and summarised per rule, not listed one per line.
  EXPECT_NE(imported_->err.find("notes recorded with the runs (facts, not problems)"),
            std::string::npos)
      << imported_->err;
  EXPECT_NE(imported_->err.find("sequence-gap: "), std::string::npos) << imported_->err;
  const auto ls = nlohmann::json::parse(run_split(cli("ls" + study() + "--json"), *dir_).out);
  EXPECT_GT(ls["totals"]["discarded_runs"].get<int>(), 0) << "a halted run, kept as discarded";
  EXPECT_GT(ls["totals"]["runs_with_notes"].get<int>(), 0);
  EXPECT_EQ(ls["totals"]["runs_with_warnings"], 0);
}

// Item 1: seeds are unsigned decimals (as in the run key), a parameter column has one unit, and
// every table with a source column has an emulated column.
TEST_F(Interfaces, SeedsAreUnsignedAndParameterColumnsHaveOneUnit) {
  const auto runs = run_split(cli("export" + study() + "--table runs"), *dir_);
  ASSERT_EQ(runs.exit_code, 0) << runs.err;
  const auto csv = parse(runs.out);
  const auto id = column(csv, "run_id"), seed = column(csv, "seed");
  int sim_rows = 0;
  for (const auto& row : csv.rows) {
    const auto at = row[id].find(":seed=");
    if (at == std::string::npos) {
      EXPECT_EQ(row[seed], "NA") << row[id];  // lab runs have no simulator seed
      continue;
    }
    ++sim_rows;
    EXPECT_EQ(row[seed], row[id].substr(at + 6)) << "the seed column is the run key's seed";
    EXPECT_EQ(row[seed].find('-'), std::string::npos);
  }
  EXPECT_EQ(sim_rows, 8);
  const auto json = nlohmann::json::parse(
      run_split(cli("export" + study() + "--table runs --format json --source sim"), *dir_).out);
  for (const auto& row : json["rows"]) {
    const std::string key = row["run_id"];
    EXPECT_TRUE(row["seed"].is_number_unsigned());
    EXPECT_EQ(std::to_string(row["seed"].get<std::uint64_t>()), key.substr(key.find("seed=") + 5));
  }

  const auto robots = parse(run_split(cli("export" + study() + "--table robots"), *dir_).out);
  const auto strategy = column(robots, "strategy");
  const auto p = column(robots, "leave_probability_per_s");
  const auto rest = column(robots, "rest_time_s");
  const auto equivalent = column(robots, "rest_equivalent_s");
  for (const auto& row : robots.rows) {
    if (row[p] == "NA" && row[rest] == "NA")
      continue;  // a robot that logged no parameter
    if (row[strategy] == "labella") {
      EXPECT_EQ(row[rest], "NA");
      EXPECT_NEAR(std::stod(row[equivalent]), 1.0 / std::stod(row[p]), 1e-9);
    } else {
      EXPECT_EQ(row[p], "NA");
      EXPECT_EQ(row[equivalent], row[rest]);
    }
  }
  for (const char* table : {"robots", "events"}) {
    const auto text = run_split(cli("export" + study() + "--table " + table), *dir_).out;
    const auto data = parse(text.substr(0, text.find('\n') + 1));
    EXPECT_EQ(data.header[1], "source") << table;
    EXPECT_EQ(data.header[2], "emulated") << table;
  }
  // The simulate summary speaks the same column names.
  const auto summary = parse(read_text(*dir_ / "summary.csv"));
  EXPECT_EQ(summary.header[0], "source");
  EXPECT_EQ(summary.header[1], "emulated");
  EXPECT_EQ(summary.header[4], "prey_probability_per_s");
}

// Item 2: `export --table runs` feeds the stats commands directly (long form), through a pipe.
TEST_F(Interfaces, StatsReadTheExportInLongFormFromStdin) {
  const std::string pipe = cli("export" + study() + "--table runs --source sim") + " | ";
  const auto long_form =
      run_split(pipe + cli("stats friedman - --block instance_id --treatment strategy --value "
                           "efficiency_prey_per_duty_h --json"),
                *dir_);
  ASSERT_EQ(long_form.exit_code, 0) << long_form.err;
  const auto result = nlohmann::json::parse(long_form.out);
  EXPECT_EQ(result["schema_version"], 1);
  EXPECT_EQ(result["n_blocks"], 4);
  EXPECT_EQ(result["provenance"]["input"]["path"], "stdin");
  EXPECT_EQ(result["provenance"]["input"]["treatment"], "strategy");  // how it was read
  // The same numbers from the wide table built by hand.
  const auto csv =
      parse(run_split(cli("export" + study() + "--table runs --source sim"), *dir_).out);
  std::map<std::string, std::map<std::string, double>> blocks;
  for (const auto& row : csv.rows) {
    blocks[row[column(csv, "instance_id")]][row[column(csv, "strategy")]] =
        std::stod(row[column(csv, "efficiency_prey_per_duty_h")]);
  }
  Eigen::MatrixXd wide(static_cast<Eigen::Index>(blocks.size()), 2);
  Eigen::Index r = 0;
  for (const auto& [block, cells] : blocks) {
    wide(r, 0) = cells.at("labella");
    wide(r, 1) = cells.at("li");
    ++r;
  }
  const auto expected = preylab::stats::friedman_test(wide);
  EXPECT_NEAR(result["statistic"].get<double>(), expected.statistic, 1e-12);
  EXPECT_NEAR(result["p_value"].get<double>(), expected.p_value, 1e-12);

  const auto posthoc =
      run_split(pipe + cli("stats posthoc - --block instance_id --treatment strategy --value "
                           "captured_prey_NOPE"),
                *dir_);
  EXPECT_EQ(posthoc.exit_code, 2);
  EXPECT_NE(posthoc.err.find("no column 'captured_prey_NOPE' (columns: run_id,"), std::string::npos)
      << posthoc.err;
  // Both sources in one long table: a block has two rows of a strategy, and the error says so.
  const auto mixed = run_split(cli("export" + study() + "--table runs") + " | " +
                                   cli("stats friedman - --block instance_id --treatment "
                                       "strategy --value retrieved_prey"),
                               *dir_);
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("has a second strategy"), std::string::npos) << mixed.err;
  // Two block columns keep the sources apart.
  EXPECT_EQ(run_split(cli("export" + study() + "--table runs") + " | " +
                          cli("stats friedman - --block source,instance_id --treatment "
                              "strategy --value retrieved_prey"),
                      *dir_)
                .exit_code,
            0);
}

// Items 2 and 7: --out - writes stdout; a format that contradicts the file name is refused.
TEST_F(Interfaces, OutDashIsStdoutAndFormatMustMatchTheExtension) {
  const fs::path cwd = *dir_ / "stdout-case";
  fs::create_directories(cwd);
  const auto r = run_split("cd '" + cwd.string() + "' && " +
                               cli("histogram" + study() + "--setup 4x0.01 --format csv --out -"),
                           *dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("source,emulated,setup,", 0), 0u) << r.out.substr(0, 200);
  EXPECT_FALSE(fs::exists(cwd / "-")) << "no file named -";
  const auto histogram = parse(r.out);
  std::set<std::string> sources;
  for (const auto& row : histogram.rows) {
    sources.insert(row[0]);
    EXPECT_EQ(row[1], row[0] == "real" ? "TRUE" : "FALSE");  // lab runs here are emulated
  }
  EXPECT_EQ(sources, (std::set<std::string>{"real", "sim"})) << "default --source both";

  const auto mismatch = run_split(
      cli("histogram" + study() + "--setup 4x0.01 --format svg --out " + (cwd / "x.png").string()),
      *dir_);
  EXPECT_EQ(mismatch.exit_code, 1);
  EXPECT_NE(mismatch.err.find("--format svg does not match --out"), std::string::npos)
      << mismatch.err;
  EXPECT_FALSE(fs::exists(cwd / "x.png"));
  const auto svg =
      run_split(cli("histogram" + study() + "--setup 4x0.01 --format svg --out -"), *dir_);
  ASSERT_EQ(svg.exit_code, 0) << svg.err;
  EXPECT_NE(svg.out.find("<svg"), std::string::npos);
  EXPECT_NE(svg.out.find("emulated"), std::string::npos) << "emulated runs are named so";
}

// Item 4: one vocabulary: comma-separated and repeated options mean the same, and unknown
// values are answered with the valid ones.
TEST_F(Interfaces, OneOptionVocabulary) {
  const auto comma =
      run_split(cli("export" + study() + "--table runs --strategy labella,li"), *dir_);
  const auto repeated =
      run_split(cli("export" + study() + "--table runs --strategy labella --strategy li"), *dir_);
  ASSERT_EQ(comma.exit_code, 0) << comma.err;
  EXPECT_EQ(comma.out, repeated.out);
  EXPECT_EQ(parse(comma.out).rows.size(), 16u) << "default --source both";
  EXPECT_EQ(parse(run_split(cli("export" + study() + "--table runs --source real"), *dir_).out)
                .rows.size(),
            8u);
  const auto unknown =
      run_split(cli("export" + study() + "--table runs --strategy alliance"), *dir_);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("valid values: labella, li"), std::string::npos) << unknown.err;
  const auto setup = run_split(cli("export" + study() + "--table runs --setup 6x0.02"), *dir_);
  EXPECT_EQ(setup.exit_code, 2);
  EXPECT_NE(setup.err.find("valid values: 4x0.01"), std::string::npos) << setup.err;
  const auto simulate = run_split(
      cli("simulate --out " + (*dir_ / "never").string() + " --strategy labela --quiet"), *dir_);
  EXPECT_EQ(simulate.exit_code, 2);
  EXPECT_NE(simulate.err.find("valid values: labella, alliance, li, fixed"), std::string::npos)
      << simulate.err;
}

// Item 3: --json with schema_version on the commands that print results.
TEST_F(Interfaces, JsonEverywhereWithSchemaVersion) {
  const fs::path out = *dir_ / "json";
  fs::create_directories(out);
  const std::vector<std::string> commands = {
      "analyze" + study() + "--resamples 200 --out " + (out / "analyze").string() + " --json",
      "histogram" + study() + "--setup 4x0.01 --out " + (out / "h.csv").string() + " --json",
      "simulate --sizes 2 --prey-probabilities 0.01 --strategy fixed --runs 1 --duration 60 "
      "--quiet --json --out " +
          (out / "sim").string(),
      "instances generate --prey-probability 0.01 --count 1 --seed 3 --duration 60 --json --out " +
          (out / "inst").string(),
      "ls" + study() + "--json",
      "export" + study() + "--table runs --format json",
  };
  for (const auto& command : commands) {
    const auto r = run_split(cli(command), *dir_);
    ASSERT_EQ(r.exit_code, 0) << command << "\n" << r.err;
    const auto json = nlohmann::json::parse(r.out);
    EXPECT_EQ(json["schema_version"], 1) << command;
  }
  const auto analyze = nlohmann::json::parse(
      run_split(cli(commands[0]), *dir_).out);  // a re-run replaces the folder
  EXPECT_EQ(analyze["command"], "analyze");
  EXPECT_EQ(analyze["report"], (out / "analyze" / "index.html").string());
  EXPECT_FALSE(analyze["friedman"].empty());
  for (const auto& row : analyze["friedman"])
    EXPECT_EQ(row["emulated"], row["source"] == "real") << row.dump();
}

// Item 6: a report folder is replaced as a whole; --out that looks like a file is an error;
// --source filters every table and count; plurals are right.
TEST_F(Interfaces, ReportFoldersAreReplacedAsAWhole) {
  const fs::path report = *dir_ / "report";
  const std::string analyze = "analyze" + study() + "--resamples 200 --quiet --out ";
  auto r = run_split(cli(analyze + report.string() + "/"), *dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("report: " + (report / "index.html").string() + "\n"), std::string::npos)
      << "one slash: " << r.out;
  write_text(report / "figures" / "stale.svg", "<svg/>");
  r = run_split(cli(analyze + report.string() + " --source sim"), *dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(report / "figures" / "stale.svg")) << "a re-run leaves no stale file";
  for (const auto& entry : fs::directory_iterator(*dir_)) {
    EXPECT_EQ(entry.path().filename().string().find(".report."), std::string::npos)
        << "temporary folder left: " << entry.path();
  }
  // --source sim: no lab row in any table, no lab count in the header.
  for (const auto& entry : fs::directory_iterator(report / "tables")) {
    const auto csv = parse(read_text(entry.path()));
    if (csv.header.empty() || csv.header[0] == "run_id") {
      for (const auto& row : csv.rows)
        EXPECT_EQ(row[1], "sim") << entry.path();
    } else if (csv.header[0] == "source") {
      for (const auto& row : csv.rows)
        EXPECT_EQ(row[0], "sim") << entry.path();
    }
  }
  const std::string html = read_text(report / "index.html");
  // Only sim runs are counted (the halted runs of this study are lab runs).
  EXPECT_NE(html.find("valid runs</th><td class=\"t\">8 sim</td>"), std::string::npos);
  EXPECT_EQ(html.find(" lab ("), std::string::npos);

  // Both sources: one lab session (one manifest), named so.
  ASSERT_EQ(run_split(cli(analyze + report.string()), *dir_).exit_code, 0);
  EXPECT_NE(read_text(report / "index.html").find("Lab sessions (1)"), std::string::npos);

  const auto file_like = run_split(cli(analyze + (*dir_ / "report.html").string()), *dir_);
  EXPECT_EQ(file_like.exit_code, 1);
  EXPECT_NE(file_like.err.find("looks like a file"), std::string::npos) << file_like.err;
  EXPECT_FALSE(fs::exists(*dir_ / "report.html"));
  const fs::path other = *dir_ / "papers";
  fs::create_directories(other);
  write_text(other / "thesis.tex", "keep me");
  const auto foreign = run_split(cli(analyze + other.string()), *dir_);
  EXPECT_EQ(foreign.exit_code, 1);
  EXPECT_EQ(read_text(other / "thesis.tex"), "keep me");

  const auto one = run_split(cli("histogram" + study() +
                                 "--setup 4x0.01 --source sim --strategy "
                                 "li --out " +
                                 (*dir_ / "one.csv").string()),
                             *dir_);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_NE(one.err.find("(1 histogram, "), std::string::npos) << one.err;
}

// Item 8: the progress bar is drawn on a terminal only, and --quiet removes it.
TEST_F(Interfaces, ProgressOnATerminalUnlessQuiet) {
  if (run_command("python3 -c 'import pty'").exit_code != 0)
    GTEST_SKIP() << "no python3 pty module to give the command a terminal";
  const std::string simulate =
      "simulate --sizes 2 --prey-probabilities 0.01 --strategy fixed --runs 2 --duration 60 "
      "--summary /dev/null --out " +
      (*dir_ / "tty").string();
  // pty.spawn runs the command on a pseudo-terminal and copies what it wrote to stdout.
  const auto on_terminal = [&](const std::string& arguments) {
    return run_command("python3 -c 'import pty, sys; pty.spawn(sys.argv[1:])' " + cli(arguments) +
                       " < /dev/null")
        .output;
  };
  const std::string shown = on_terminal(simulate);
  EXPECT_NE(shown.find("ETA"), std::string::npos) << shown;
  // --summary /dev/null writes into the device; a rename over it would replace /dev/null itself.
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_NE(shown.find("simulate: 2 runs"), std::string::npos) << shown;
  // --quiet leaves warnings and errors only on stderr: no bar, no "simulate: N runs" note.
  const std::string quiet = on_terminal(simulate + "-2 --quiet");
  EXPECT_EQ(quiet.find("simulate: 2 runs"), std::string::npos) << quiet;
  EXPECT_EQ(quiet.find("ETA"), std::string::npos) << quiet;
}

}  // namespace
