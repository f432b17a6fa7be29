#include "analysis/results.hpp"

#include <gtest/gtest.h>

#include "synthetic_study.hpp"

namespace v = preylab::analysis;
using namespace preylab::testing;  // synthetic runs and instances, RunSource, Setup

namespace {

v::StudyData small_study() {
  std::vector<preylab::core::Run> runs;
  std::vector<preylab::core::Instance> instances;
  for (int b = 0; b < 6; ++b) {
    const std::string id = "i" + std::to_string(b);
    instances.push_back(synthetic_instance(id, 30));
    for (auto source : {RunSource::sim, RunSource::real}) {
      runs.push_back(synthetic_run(source, {4, 0.005}, "a", id, 3, 10 + b, 3000));
      runs.push_back(synthetic_run(source, {4, 0.005}, "b,\"q\"", id, 3, 12 + b % 2, 3000));
    }
  }
  runs.back().operator_name = "<script>x</script>";
  return v::gather(runs, instances);
}

TEST(Results, JsonHasSchemaProvenanceAndRequiredArrays) {
  const v::StudyData data = small_study();
  v::ValidationOptions options;
  options.power_replicates = 20;
  options.bootstrap = 100;
  options.histogram_permutations = 100;
  const v::ValidationResult result = v::validate(data, options);
  const auto json = v::validation_results_json(data, result, {"validate", "abc", 5, 1000, "both"});
  EXPECT_EQ(json["schema_version"], v::kResultsSchemaVersion);
  EXPECT_EQ(json["provenance"]["seed"], 5);
  EXPECT_EQ(json["provenance"]["study_content_hash"], "abc");
  for (const char* name : {"friedman", "pairwise", "capture_percent", "validation"}) {
    ASSERT_TRUE(json[name].is_array()) << name;
    EXPECT_FALSE(json[name].empty()) << name;
  }
  for (const char* key : {"metric", "scope", "source", "statistic", "df", "p_value", "n_blocks"}) {
    EXPECT_TRUE(json["friedman"][0].contains(key)) << key;
  }
  for (const char* key : {"metric", "scope", "source", "a", "b", "alternative", "statistic",
                          "p_value", "p_adjusted", "method", "floor_p"}) {
    EXPECT_TRUE(json["pairwise"][0].contains(key)) << key;
  }
  for (const char* key : {"setup", "metric", "a", "b", "sim_decision", "real_decision", "floor_p",
                          "n_needed", "agreement"}) {
    EXPECT_TRUE(json["validation"][0].contains(key)) << key;
  }
  // Same study and seed: the same bytes.
  const v::ValidationResult again = v::validate(data, options);
  EXPECT_EQ(json.dump(),
            v::validation_results_json(data, again, {"validate", "abc", 5, 1000, "both"}).dump());
}

TEST(Results, CsvTablesQuoteUserStrings) {
  const v::StudyData data = small_study();
  const v::AnalysisResult sim = v::analyze(data, RunSource::sim, {});
  const auto tables = v::analysis_tables(data, {&sim});
  ASSERT_TRUE(tables.contains("capture_percent.csv"));
  const std::string capture = preylab::core::csv_text(tables.at("capture_percent.csv"));
  EXPECT_EQ(capture.rfind("source,emulated,setup,colony_size,prey_probability_per_s,strategy,", 0),
            0u);
  EXPECT_NE(capture.find("\"b,\"\"q\"\"\""), std::string::npos);  // RFC 4180 quoting
  EXPECT_NE(
      preylab::core::csv_text(tables.at("run_metrics.csv")).find("efficiency_prey_per_duty_h"),
      std::string::npos);
}

}  // namespace
