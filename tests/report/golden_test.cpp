// Golden numbers of `preylab validate --seed 1` on the bundled sample_logs/ (the README's main
// job). golden/sample_logs_validate.json pins the Friedman rows, capture percentages, decisions,
// floors, power, the verdict family and the verdicts; the real Friedman values below were checked
// independently with GNU R 4.2.2 friedman.test on tables/run_metrics.csv.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace fs = std::filesystem;
using preylab::testing::cli;
using preylab::testing::read_text;
using preylab::testing::run_command;

namespace {

const nlohmann::json* find_row(const nlohmann::json& rows, const nlohmann::json& key) {
  for (const auto& row : rows) {
    bool match = true;
    for (const auto& [k, value] : key.items())
      match = match && row.contains(k) && row[k] == value;
    if (match)
      return &row;
  }
  return nullptr;
}

TEST(SampleLogsGolden, ValidateReproducesThePinnedResults) {
  const fs::path logs = fs::path(PREYLAB_SOURCE_DIR) / "sample_logs";
  ASSERT_TRUE(fs::exists(logs / "sim")) << "sample_logs/ is missing";
  const auto dir = preylab::testing::fresh_dir("preylab-golden");
  const std::string study = (dir / "sample.db").string();
  const auto imported = run_command(cli("import --study " + study + " " + logs.string()));
  ASSERT_EQ(imported.exit_code, 0) << imported.output;
  const auto out = dir / "validate";
  const auto r =
      run_command(cli("validate --study " + study + " --out " + out.string() + " --seed 1"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto json = nlohmann::json::parse(read_text(out / "results.json"));
  const auto golden = nlohmann::json::parse(
      read_text(fs::path(PREYLAB_SOURCE_DIR) / "tests/report/golden/sample_logs_validate.json"));

  // GNU R 4.2.2 friedman.test on the real (emulated) runs, computed on tables/run_metrics.csv
  // (one row per block, complete blocks only) after sample_logs/ was regenerated with the
  // default world version 2 and lab profile version 3 (nest crowding; lab seed 2006):
  // efficiency 4x0.005 8.4, p 0.0149955768204777; 4x0.01 8.4, p 0.0149955768204777; both setups
  // 16.8, p 0.000224867324178848; captured prey 4x0.005 2.47058823529412, p 0.290749235309986;
  // 4x0.01 9.33333333333333, p 0.00940356255149521; both setups 10.4571428571429, p
  // 0.00536117866133259.
  const std::vector<std::tuple<std::string, std::string, double, double>> r_values{
      {"efficiency", "4x0.005", 8.4, 0.0149955768204777},
      {"efficiency", "4x0.01", 8.4, 0.0149955768204777},
      {"efficiency", "all", 16.8, 0.000224867324178848},
      {"captured_prey", "4x0.005", 2.47058823529412, 0.290749235309986},
      {"captured_prey", "4x0.01", 9.33333333333333, 0.00940356255149521},
      {"captured_prey", "all", 10.4571428571429, 0.00536117866133259}};
  for (const auto& [metric, scope, statistic, p] : r_values) {
    const auto* row =
        find_row(json["friedman"], {{"source", "real"}, {"metric", metric}, {"scope", scope}});
    ASSERT_NE(row, nullptr) << metric << " " << scope;
    EXPECT_NEAR((*row)["statistic"].get<double>(), statistic, 1e-12 * statistic);
    EXPECT_NEAR((*row)["p_value"].get<double>(), p, 1e-12);
  }

  for (const auto& g : golden["friedman"]) {
    const auto* row =
        find_row(json["friedman"],
                 {{"source", g["source"]}, {"metric", g["metric"]}, {"scope", g["scope"]}});
    ASSERT_NE(row, nullptr) << g.dump();
    EXPECT_EQ((*row)["n_blocks"], g["n_blocks"]) << g.dump();
    EXPECT_NEAR((*row)["statistic"].get<double>(), g["statistic"].get<double>(), 1e-9) << g.dump();
    EXPECT_NEAR((*row)["p_value"].get<double>(), g["p_value"].get<double>(),
                1e-9 * std::max(1e-300, g["p_value"].get<double>()))
        << g.dump();
  }
  for (const auto& g : golden["capture_percent"]) {
    const auto* row =
        find_row(json["capture_percent"],
                 {{"source", g["source"]}, {"setup", g["setup"]}, {"strategy", g["strategy"]}});
    ASSERT_NE(row, nullptr) << g.dump();
    EXPECT_EQ((*row)["captured"], g["captured"]);
    EXPECT_EQ((*row)["appeared"], g["appeared"]);
    EXPECT_EQ((*row)["best"], g["best"]);
  }
  for (const auto& g : golden["pairwise"]) {
    const auto* row = find_row(json["pairwise"], {{"source", g["source"]},
                                                  {"metric", g["metric"]},
                                                  {"scope", g["scope"]},
                                                  {"a", g["a"]},
                                                  {"b", g["b"]}});
    ASSERT_NE(row, nullptr) << g.dump();
    EXPECT_EQ((*row)["method"], g["method"]);
    EXPECT_DOUBLE_EQ((*row)["p_value"].get<double>(), g["p_value"].get<double>()) << g.dump();
    EXPECT_DOUBLE_EQ((*row)["p_adjusted"].get<double>(), g["p_adjusted"].get<double>()) << g.dump();
    EXPECT_DOUBLE_EQ((*row)["floor_p"].get<double>(), g["floor_p"].get<double>()) << g.dump();
  }
  ASSERT_EQ(json["validation"].size(), golden["validation"].size());
  for (const auto& g : golden["validation"]) {
    const auto* row =
        find_row(json["validation"],
                 {{"setup", g["setup"]}, {"metric", g["metric"]}, {"a", g["a"]}, {"b", g["b"]}});
    ASSERT_NE(row, nullptr) << g.dump();
    for (const char* key :
         {"sim_decision", "real_decision", "floor_p", "n_for_alpha", "n_needed", "agreement"}) {
      EXPECT_EQ((*row)[key], g[key]) << key << " " << g.dump();
    }
  }
  for (const auto& g : golden["verdicts"]) {
    const auto* row = find_row(json["verdicts"], {{"scope", g["scope"]}});
    ASSERT_NE(row, nullptr);
    EXPECT_EQ((*row)["verdict_text"], g["verdict_text"]) << g.dump();
    EXPECT_EQ((*row)["verdict"], g["verdict"]) << g.dump();
  }
  // The family that decides: the emulated lab profile version 3 (sim/params/lab.toml, fitted to
  // the thesis' real robots, docs/calibration.md) shows no level or strategy-effect difference
  // from sim beyond chance on 5 blocks per setup, so no member is rejected; with 5 runs per cell
  // no level is shown within its 10 % margin yet, so every scope is inconclusive.
  ASSERT_EQ(json["family"].size(), golden["family"].size());
  for (const auto& g : golden["family"]) {
    const auto* row = find_row(
        json["family"], {{"scope", g["scope"]}, {"metric", g["metric"]}, {"kind", g["kind"]}});
    ASSERT_NE(row, nullptr) << g.dump();
    EXPECT_EQ((*row)["rejected"], g["rejected"]) << g.dump();
  }
  // The design's look and members: the study's first validation is look 1 (anytime), and every
  // level and effect keeps its claim; recorded_at is not pinned (null for this validation's own
  // look, set by the store when it is recorded).
  EXPECT_EQ(json["design"], "anytime");
  ASSERT_EQ(json["looks"].size(), golden["looks"].size());
  for (std::size_t i = 0; i < golden["looks"].size(); ++i) {
    for (const auto& [key, value] : golden["looks"][i].items())
      EXPECT_EQ(json["looks"][i][key], value) << key;
    EXPECT_TRUE(json["looks"][i]["recorded_at"].is_null());
  }
  ASSERT_EQ(json["members"].size(), golden["members"].size());
  for (const auto& g : golden["members"]) {
    const auto* row = find_row(json["members"], {{"scope", g["scope"]},
                                                 {"metric", g["metric"]},
                                                 {"kind", g["kind"]},
                                                 {"strategy", g["strategy"]},
                                                 {"a", g["a"]},
                                                 {"b", g["b"]}});
    ASSERT_NE(row, nullptr) << g.dump();
    for (const char* key :
         {"cells", "margin_rule", "claim", "inside", "differs", "beyond", "opposite_sign"})
      EXPECT_EQ((*row)[key], g[key]) << key << " " << g.dump();
    for (const char* key : {"margin", "estimate"}) {
      const double expected = g[key].get<double>();
      EXPECT_NEAR((*row)[key].get<double>(), expected, 1e-9 * std::max(1.0, std::abs(expected)))
          << key << " " << g.dump();
    }
  }
  // A second validation of the unchanged study adds no look and keeps the verdicts; its one
  // recorded look now has the store's time.
  const auto again_out = dir / "validate-again";
  const auto again = run_command(
      cli("validate --study " + study + " --out " + again_out.string() + " --seed 1 --quiet"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  const auto again_json = nlohmann::json::parse(read_text(again_out / "results.json"));
  ASSERT_EQ(again_json["looks"].size(), 1u);
  EXPECT_FALSE(again_json["looks"][0]["is_new"].get<bool>());
  EXPECT_TRUE(again_json["looks"][0]["recorded_at"].is_string());
  EXPECT_EQ(again_json["verdicts"], json["verdicts"]);
  EXPECT_EQ(again_json["members"], json["members"]);

  // With 5 real pairs and Holm over 3 no real pairwise test can reach 0.05 (docs/method.md §7).
  for (const auto& row : json["validation"]) {
    if (row["setup"] != "all") {
      EXPECT_EQ(row["real_n"], 5);
      // 3/32 without zero differences; ties in captured prey (d = 0) raise it further.
      EXPECT_GE(row["floor_p"].get<double>(), 3.0 / 32.0);
      EXPECT_FALSE(row["real_can_reach_alpha"].get<bool>());
    }
  }
  fs::remove_all(dir);
}

}  // namespace
