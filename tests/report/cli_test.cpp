// `preylab analyze`, `validate` and `histogram` end to end on a small emulated campaign made by
// `preylab simulate --emit both`, whose lab manifests are edited so that the operator and the
// run notes carry HTML and script (the report must escape them).
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "stats/friedman.hpp"

namespace fs = std::filesystem;
using preylab::testing::cli;
using preylab::testing::count_of;
using preylab::testing::read_text;
using preylab::testing::run_command;

namespace {

const std::string kEvilOperator = R"(<script>alert("op")</script> & <b>Ann</b>)";
const std::string kEvilNotes = R"(<img src=x onerror=alert(1)> left gripper sticky)";

class AnalysisCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(preylab::testing::fresh_dir("preylab-analysis-cli"));
    const auto camp = *dir_ / "camp";
    const auto sim =
        run_command(cli("simulate --sizes 4 --prey-probabilities 0.005,0.01 --runs 6 --emit both "
                        "--threads 1 --quiet --seed 3 --out " +
                        camp.string()));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    for (const auto& entry : fs::recursive_directory_iterator(camp)) {
      if (entry.path().extension() != ".toml")
        continue;
      std::string text = read_text(entry.path());
      const auto op = text.find("\noperator = ");
      if (op != std::string::npos) {
        const auto end = text.find('\n', op + 1);
        text.replace(op + 1, end - op - 1, "operator = '" + kEvilOperator + "'");
      }
      // The session's own notes (the first line of every run's notes).
      const auto notes = text.find("notes = \"EMULATED");
      if (notes != std::string::npos)
        text.insert(notes + 9, kEvilNotes + " ");
      preylab::testing::write_text(entry.path(), text);
    }
    study_ = new std::string((*dir_ / "study.db").string());
    const auto imported =
        run_command(cli("import --lenient --study " + *study_ + " " + camp.string()));
    ASSERT_EQ(imported.exit_code, 0) << imported.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete study_;
  }
  static nlohmann::json results(const fs::path& out) {
    return nlohmann::json::parse(read_text(out / "results.json"));
  }
  // A copy of the study for one test: `validate` records its look in the study it validates,
  // and the margins fixed at a look bind the later ones, so tests do not share one.
  static std::string own_study(const std::string& name) {
    const fs::path copy = *dir_ / (name + ".db");
    fs::copy_file(*study_, copy, fs::copy_options::overwrite_existing);
    return copy.string();
  }

  static fs::path* dir_;
  static std::string* study_;
};
fs::path* AnalysisCli::dir_ = nullptr;
std::string* AnalysisCli::study_ = nullptr;

TEST_F(AnalysisCli, ValidateWritesTheReportFolderAndVerdicts) {
  const auto out = *dir_ / "validate";
  const auto r =
      run_command(cli("validate --study " + own_study("validate") + " --out " + out.string() +
                      " --seed 1 --resamples 2000 --power-replicates 50 --margin "
                      "efficiency=3"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("Overall: "), std::string::npos);
  EXPECT_NE(r.output.find("Recorded look 1 (anytime"), std::string::npos) << r.output;
  for (const char* f :
       {"index.html", "results.json", "tables/validation.csv", "tables/friedman.csv",
        "tables/pairwise.csv", "tables/capture_percent.csv", "tables/histograms.csv",
        "tables/looks.csv", "tables/members.csv", "figures/sim_vs_real_4x0.01.svg",
        "figures/sim_vs_real_4x0.01.png", "figures/efficiency_sim.svg",
        "figures/sequences_4x0.005.svg", "figures/sequences_4x0.01.svg",
        "figures/sequences_all.svg", "figures/sequences_all.png", "figures/sequences_all.csv"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const auto json = results(out);
  EXPECT_EQ(json["schema_version"], 1);
  EXPECT_EQ(json["provenance"]["seed"], 1);
  EXPECT_EQ(json["provenance"]["resamples"], 2000);
  EXPECT_EQ(json["provenance"]["study_content_hash"].get<std::string>().size(), 64u);
  ASSERT_FALSE(json["validation"].empty());
  for (const auto& row : json["validation"]) {
    const std::string agreement = row["agreement"];
    EXPECT_TRUE(agreement == "same decision" || agreement == "opposite decisions" ||
                agreement == "sim only" || agreement == "real only" || agreement == "neither")
        << agreement;
    // 6 real pairs per setup, Holm over 3: the floor is exactly 3/64 without zero differences.
    // Holm over 3 pairs: the real floor is at least 3/2^N (more with zero differences).
    const int n = row["real_n"];
    EXPECT_GE(row["floor_p"].get<double>(), std::min(1.0, 3.0 / std::ldexp(1.0, n)) - 1e-15);
    if (row["setup"] != "all") {
      EXPECT_LE(n, 6);  // 6 runs per strategy, minus discarded ones
    }
  }
  for (const auto& row : json["discrepancy"]) {
    if (row["metric"] == "efficiency") {
      EXPECT_EQ(row["requested_margin"], 3.0);
    }
  }
  EXPECT_EQ(json["verdicts"].back()["scope"], "overall");
  for (const auto& row : json["verdicts"]) {
    const std::string verdict = row["verdict"];
    EXPECT_TRUE(verdict == "not invalidated" || verdict == "contradicted" ||
                verdict == "inconclusive")
        << verdict;
  }
  EXPECT_TRUE(json["study"]["emulated_real_runs"].get<int>() > 0);
  // Every lab run is emulated: the banner stands above the verdict, and what a person reads says
  // "emulated", never "real" (results.json keeps source = real).
  const std::string html = read_text(out / "index.html");
  const auto banner = html.find("Emulated data.");
  ASSERT_NE(banner, std::string::npos);
  EXPECT_LT(banner, html.find("Overall verdict"));
  EXPECT_EQ(html.find("<th class=\"t\">real</th>"), std::string::npos);
  EXPECT_EQ(html.find("<td class=\"t\">real</td>"), std::string::npos);
  EXPECT_EQ(html.find("sim vs real"), std::string::npos);
  EXPECT_NE(html.find("sim vs emulated"), std::string::npos);
  EXPECT_EQ(read_text(out / "figures/sim_vs_real_4x0.01.svg").find(" real"), std::string::npos);

  // The design, the Looks table (this validation is look 1) and the sequences figures, inline.
  EXPECT_EQ(json["design"], "anytime");
  ASSERT_EQ(json["looks"].size(), 1u);
  EXPECT_TRUE(json["looks"][0]["is_new"].get<bool>());
  EXPECT_NE(html.find("Design — anytime: valid however often you validate."), std::string::npos);
  const auto looks = html.find("<h2 id=\"looks\">Looks</h2>");
  ASSERT_NE(looks, std::string::npos);
  EXPECT_NE(html.find("<td>1</td><td class=\"t\">this validation</td><td class=\"t\">anytime"),
            std::string::npos);
  EXPECT_EQ(count_of(html, "<figure id=\"fig-sequences_"), 3u);
  EXPECT_GT(html.find("<figure id=\"fig-sequences_4x0.01\""), looks);
  EXPECT_NE(html.find("<h2 id=\"members\">"), std::string::npos);
  // --margin efficiency=3 is the efficiency members' margin, absolute: their panel is in the
  // metric's unit; captured prey keeps 10 % of sim, in % of sim.
  const std::string figure = read_text(out / "figures/sequences_4x0.01.svg");
  EXPECT_NE(figure.find("lab − sim (prey per duty hour)"), std::string::npos);
  EXPECT_NE(figure.find("lab − sim (% of sim)"), std::string::npos);
  EXPECT_EQ(figure.find("real"), std::string::npos);
  const std::string table = read_text(out / "figures/sequences_4x0.01.csv");
  EXPECT_EQ(table.rfind("scope,metric,member,look,lab_runs_per_cell,cells,unit,estimate,low,high,"
                        "margin\n",
                        0),
            0u)
      << table.substr(0, 200);
  EXPECT_NE(table.find("4x0.01,efficiency,all strategies,1,"), std::string::npos);
  for (const auto& m : json["members"]) {
    if (m["metric"] == "efficiency" && m["kind"] == "level") {
      EXPECT_EQ(m["margin"], 3.0) << m.dump();
      EXPECT_EQ(m["margin_rule"], "3") << m.dump();
    }
  }
}

TEST_F(AnalysisCli, SameStudyAndSeedGiveIdenticalResults) {
  // The first validation records look 1; the study then no longer changes, and neither do the
  // results: the same bytes, the recorded look's time included (it is the study's).
  const std::string study = own_study("same");
  const auto first = *dir_ / "same-first";
  const auto a = *dir_ / "same-a";
  const auto b = *dir_ / "same-b";
  const std::string args = " --seed 9 --resamples 1000 --power-replicates 20";
  for (const auto& out : {first, a, b}) {
    ASSERT_EQ(
        run_command(cli("validate --study " + study + " --out " + out.string() + args)).exit_code,
        0);
  }
  EXPECT_EQ(read_text(a / "results.json"), read_text(b / "results.json"));
  EXPECT_EQ(read_text(a / "tables/pairwise.csv"), read_text(b / "tables/pairwise.csv"));
  EXPECT_EQ(read_text(a / "index.html"), read_text(b / "index.html"));
  // Against the first, only the look changed: recorded now, no longer this validation's own.
  auto recorded = results(first);
  auto again = results(a);
  EXPECT_TRUE(recorded["looks"][0]["is_new"].get<bool>());
  EXPECT_FALSE(again["looks"][0]["is_new"].get<bool>());
  recorded.erase("looks");
  again.erase("looks");
  EXPECT_EQ(recorded, again);
}

TEST_F(AnalysisCli, OperatorAndNotesFromTheManifestAppearEscaped) {
  const auto out = *dir_ / "escape";
  ASSERT_EQ(run_command(cli("validate --study " + own_study("escape") + " --out " + out.string() +
                            " --resamples 500 --power-replicates 10"))
                .exit_code,
            0);
  const std::string html = read_text(out / "index.html");
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(html.find("<b>Ann"), std::string::npos);
  EXPECT_NE(
      html.find("&lt;script&gt;alert(&quot;op&quot;)&lt;/script&gt; &amp; &lt;b&gt;Ann&lt;/b&gt;"),
      std::string::npos);
  EXPECT_NE(html.find("&lt;img src=x onerror=alert(1)&gt; left gripper sticky"), std::string::npos);
  // The JSON keeps the text as imported.
  EXPECT_EQ(results(out)["study"]["lab_sessions"][0]["operator"], kEvilOperator);
}

TEST_F(AnalysisCli, ReportLoadsInHeadlessChromiumWithEveryFigure) {
  const auto out = *dir_ / "chromium";
  ASSERT_EQ(run_command(cli("validate --study " + own_study("chromium") + " --out " + out.string() +
                            " --resamples 500 --power-replicates 10"))
                .exit_code,
            0);
  ASSERT_EQ(run_command("command -v chromium").exit_code, 0)
      << "chromium is missing: run scripts/install-deps.sh";
  const auto profile = *dir_ / "chromium-profile";
  const auto chromium = run_command(
      "chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update "
      "--disable-sync --no-first-run --enable-logging=stderr --v=0 --user-data-dir=" +
      profile.string() + " --dump-dom file://" + (out / "index.html").string());
  ASSERT_EQ(chromium.exit_code, 0) << chromium.output.substr(0, 2000);
  // Console messages (script errors, CSP refusals, failed loads) are logged as CONSOLE lines.
  EXPECT_EQ(chromium.output.find("CONSOLE"), std::string::npos) << chromium.output.substr(0, 2000);
  EXPECT_EQ(chromium.output.find("Refused to"), std::string::npos);
  EXPECT_EQ(chromium.output.find("net::ERR"), std::string::npos);
  std::size_t figures = 0;
  for (const auto& entry : fs::directory_iterator(out / "figures"))
    figures += entry.path().extension() == ".svg";
  ASSERT_GT(figures, 5u);
  // Every figure is in the DOM as an inline SVG element Chromium parsed.
  EXPECT_EQ(count_of(chromium.output, "<figure id=\"fig-"), figures);
  EXPECT_GE(count_of(chromium.output, "<svg"), figures);
  EXPECT_NE(chromium.output.find("Overall verdict: "), std::string::npos);
}

TEST_F(AnalysisCli, AnalyzeSimOnlyMatchesAnIndependentFriedman) {
  const auto out = *dir_ / "analyze";
  const auto r = run_command(cli("analyze --study " + *study_ + " --source sim --out " +
                                 out.string() + " --resamples 1000 --pdf"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "figures/efficiency_sim.pdf"));
  const auto json = results(out);
  for (const auto& row : json["friedman"])
    EXPECT_EQ(row["source"], "sim");
  // Rebuild the sim efficiency blocks from tables/run_metrics.csv and run stats::friedman_test.
  std::map<std::string, std::map<std::string, double>>
      blocks;  // instance|seed -> strategy -> value
  std::istringstream csv(read_text(out / "tables/run_metrics.csv"));
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');)
      f.push_back(cell);
    // run_id,source,emulated,setup,colony_size,prey_probability_per_s,strategy,instance_id,
    // seed,retrieved_prey,appeared_prey,colony_duty_time_s,efficiency_prey_per_duty_h,...
    ASSERT_EQ(f.size(), 14u) << line;
    EXPECT_EQ(f[1], "sim") << "--source sim keeps only sim rows";
    blocks[f[3] + "|" + f[7] + "|" + f[8]][f[6]] = std::stod(f[12]);
  }
  Eigen::MatrixXd matrix(static_cast<Eigen::Index>(blocks.size()), 3);
  Eigen::Index row = 0;
  for (const auto& [key, cells] : blocks) {
    ASSERT_EQ(cells.size(), 3u) << key;
    Eigen::Index col = 0;
    for (const auto& [strategy, value] : cells)
      matrix(row, col++) = value;
    ++row;
  }
  const auto expected = preylab::stats::friedman_test(matrix);
  bool checked = false;
  for (const auto& f : json["friedman"]) {
    if (f["scope"] == "all" && f["metric"] == "efficiency") {
      EXPECT_EQ(f["n_blocks"], 12);
      EXPECT_NEAR(f["statistic"].get<double>(), expected.statistic, 1e-9);
      EXPECT_NEAR(f["p_value"].get<double>(), expected.p_value, 1e-12);
      checked = true;
    }
  }
  EXPECT_TRUE(checked);
}

TEST_F(AnalysisCli, HistogramExportsCsvSvgPngPdf) {
  const auto csv = *dir_ / "h.csv";
  auto r = run_command(
      cli("histogram --study " + *study_ + " --setup 4x0.01 --source both --out " + csv.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string text = read_text(csv);
  EXPECT_EQ(
      text.rfind("source,emulated,setup,colony_size,prey_probability_per_s,strategy,bin_low_s,"
                 "bin_high_s,count,robots,runs\n",
                 0),
      0u);
  // 3 strategies × 2 sources × 35 bins of 20 s over [0, 700] s (unless a value exceeds 700 s).
  EXPECT_GE(count_of(text, "\n"), 1u + 6u * 35u);
  // Counts of each histogram add up to its robots (the default axis holds every value).
  std::map<std::string, int> sums;
  std::map<std::string, int> robots;
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');)
      f.push_back(cell);
    sums[f[0] + f[5]] += std::stoi(f[8]);
    robots[f[0] + f[5]] = std::stoi(f[9]);
    EXPECT_EQ(std::stoi(f[9]), 4 * std::stoi(f[10])) << line;  // 4 robots per run
    // The lab runs of this study are emulated, and say so in every row.
    EXPECT_EQ(f[1], f[0] == "real" ? "TRUE" : "FALSE") << line;
  }
  EXPECT_EQ(sums.size(), 6u);
  for (const auto& [key, sum] : sums)
    EXPECT_EQ(sum, robots[key]) << key;
  for (const char* ext : {"svg", "png", "pdf"}) {
    const auto file = *dir_ / (std::string("h.") + ext);
    r = run_command(cli("histogram --study " + *study_ +
                        " --setup 4x0.005 --strategy labella --bin-width 50 --out " +
                        file.string()));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_GT(fs::file_size(file), 500u) << ext;
  }
  EXPECT_NE(read_text(*dir_ / "h.svg").find("<svg"), std::string::npos);
  EXPECT_EQ(
      run_command(cli("histogram --study " + *study_ + " --setup 4by0.01 --out x.csv")).exit_code,
      1);
  // Values the study does not have are rejected with the list of the valid ones.
  r = run_command(
      cli("histogram --study " + *study_ + " --setup 4x0.01 --strategy nope --out x.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("valid values: alliance, labella, li"), std::string::npos) << r.output;
  r = run_command(cli("histogram --study " + *study_ + " --setup 6x0.02 --out x.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("valid values: 4x0.005, 4x0.01"), std::string::npos) << r.output;
}

TEST_F(AnalysisCli, MissingStudyAndBadMarginAreRejected) {
  EXPECT_EQ(run_command(cli("validate --study /nonexistent/x.db --out /tmp/none")).exit_code, 2);
  EXPECT_EQ(run_command(cli("validate --study " + *study_ + " --out /tmp/none --margin speed=3"))
                .exit_code,
            1);
  EXPECT_EQ(run_command(cli("validate --study " + *study_ +
                            " --out /tmp/none --margin "
                            "efficiency=ten%"))
                .exit_code,
            1);
  EXPECT_EQ(run_command(cli("validate --study " + *study_ + " --out /tmp/none --fail-on worse"))
                .exit_code,
            1);
}

TEST_F(AnalysisCli, JsonSummaryAndFailOnExitFour) {
  const auto out = *dir_ / "validate-json";
  const std::string base = "validate --study " + own_study("json") + " --out " + out.string() +
                           " --seed 1 --resamples 2000 --power-replicates 20 --margin "
                           "captured_prey=10% --json 2>/dev/null";
  const auto plain = run_command(cli(base));
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const auto summary = nlohmann::json::parse(plain.output);
  EXPECT_EQ(summary["schema_version"], 1);
  ASSERT_FALSE(summary["verdicts"].empty());
  EXPECT_EQ(summary["verdicts"].back()["scope"], "overall");
  EXPECT_EQ(summary["overall"], summary["verdicts"].back());
  EXPECT_EQ(summary["design"], "anytime");
  EXPECT_EQ(summary["recorded_look"], 1);
  ASSERT_EQ(summary["looks"].size(), 1u);
  EXPECT_EQ(summary["looks"][0]["lab_runs"], results(out)["looks"][0]["lab_runs"]);
  EXPECT_EQ(summary["members"], results(out)["members"]);
  const std::string overall = summary["overall"]["verdict"];
  // The same verdicts as results.json.
  EXPECT_EQ(results(out)["verdicts"], summary["verdicts"]);
  // Exit 4 exactly when the overall verdict is at least as bad as --fail-on asks.
  const auto on_contradicted = run_command(cli(base + " --fail-on contradicted"));
  EXPECT_EQ(on_contradicted.exit_code, overall == "contradicted" ? 4 : 0) << overall;
  const auto on_inconclusive = run_command(cli(base + " --fail-on inconclusive"));
  EXPECT_EQ(on_inconclusive.exit_code, overall == "not invalidated" ? 0 : 4) << overall;
  EXPECT_TRUE(fs::exists(out / "index.html"));  // the report is written before exit 4
}

}  // namespace
