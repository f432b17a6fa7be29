// Parameter files: the shipped TOML files match the compiled defaults, provenance marks.
#include <gtest/gtest.h>

#include "sim/params.hpp"

namespace preylab::sim {
namespace {

const std::string kParamsDir = std::string(PREYLAB_SOURCE_DIR) + "/sim/params/";

TEST(Params, DefaultTomlMatchesCompiledDefaults) {
  const auto loaded = load_params_toml(kParamsDir + "default.toml");
  ASSERT_TRUE(loaded.ok()) << loaded.errors().front().to_string();
  EXPECT_EQ(loaded->profile, "default");
  EXPECT_TRUE(loaded->overridden_thesis.empty());
  const WorldParams defaults;
  for (const ParameterInfo& row : parameter_table()) {
    EXPECT_EQ(loaded->params.*(row.field), defaults.*(row.field)) << row.name;
  }
}

TEST(Params, LabTomlMatchesBuiltInLabProfile) {
  const auto loaded = load_params_toml(kParamsDir + "lab.toml");
  ASSERT_TRUE(loaded.ok()) << loaded.errors().front().to_string();
  EXPECT_EQ(loaded->profile, "lab");
  const WorldParams lab = lab_profile_params();
  bool differs_from_default = false;
  for (const ParameterInfo& row : parameter_table()) {
    EXPECT_EQ(loaded->params.*(row.field), lab.*(row.field)) << row.name;
    differs_from_default = differs_from_default || lab.*(row.field) != WorldParams{}.*(row.field);
  }
  EXPECT_TRUE(differs_from_default);
  EXPECT_GT(lab.discard_run_probability, 0.0);
  EXPECT_GT(lab.lost_record_probability, 0.0);
}

TEST(Params, TextMarksAssumedValues) {
  const auto text = parameter_text(WorldParams{});
  EXPECT_EQ(text.at("arena_radius_cm"), "120");  // thesis: 240 cm diameter
  EXPECT_EQ(text.at("control_step_ms"), "100");  // thesis: 100 ms
  EXPECT_EQ(text.at("carry_speed_cm_s"), "0.93 assumed");
  EXPECT_EQ(text.size(), parameter_table().size());
}

TEST(Params, ChangedThesisValueBecomesAssumed) {
  const auto loaded = parse_params_toml("[controller]\nsearch_timeout_s = 300\n", "t.toml");
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->params.search_timeout_s, 300.0);
  EXPECT_EQ(parameter_text(loaded->params, loaded->overridden_thesis).at("search_timeout_s"),
            "300 assumed");
}

TEST(Params, RejectsUnknownKeysAndBadValues) {
  const auto unknown = parse_params_toml("[robot]\nwarp_speed = 9\n", "t.toml");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.errors().front().code, "unknown-key");
  EXPECT_EQ(unknown.errors().front().where.line, 2);
  const auto text = parse_params_toml("[robot]\nsearch_speed_cm_s = \"fast\"\n", "t.toml");
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.errors().front().code, "not-a-number");
  const auto syntax = parse_params_toml("[robot\n", "t.toml");
  ASSERT_FALSE(syntax.ok());
  EXPECT_EQ(syntax.errors().front().code, "toml-syntax");
}

}  // namespace
}  // namespace preylab::sim

namespace preylab::sim {
namespace {

TEST(Params, SampleLabOverridesLoadOverTheLabProfile) {
  // sim/params/lab-sample.toml (used by scripts/make-sample-logs.sh) only drops lost records.
  const auto loaded = load_params_toml(kParamsDir + "lab-sample.toml", lab_profile_params());
  ASSERT_TRUE(loaded.ok()) << loaded.errors().front().to_string();
  EXPECT_EQ(loaded->params.lost_record_probability, 0.0);
  EXPECT_EQ(loaded->params.carry_speed_cm_s, lab_profile_params().carry_speed_cm_s);
}

}  // namespace
}  // namespace preylab::sim
