// Targets and space files, the model statistics and the distance, the evaluation cache.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "calibration/run.hpp"
#include "calibration/targets.hpp"

namespace preylab::calibration {
namespace {

const char* kSmallTargets = R"(name = "small"
runs_per_cell = 2
[[capture]]
size = 2
prey_probability = 0.01
labella = 70.0
alliance = 40.0
[[conclusion]]
kind = "lowest_capture"
strategy = "alliance"
[[conclusion]]
kind = "not_different"
metric = "captured_prey"
a = "labella"
b = "alliance"
)";

TEST(Targets, ShippedFilesLoad) {
  // sim/targets/thesis-sim.toml: the 27 cells of tests/reference-values.md §A (thesis
  // Tables 6.1-6.4).
  auto sim = load_targets_toml(std::string(PREYLAB_SOURCE_DIR) + "/sim/targets/thesis-sim.toml");
  ASSERT_TRUE(sim.ok()) << sim.errors().front().to_string();
  EXPECT_EQ(sim.value().cells.size(), 27u);
  EXPECT_EQ(sim.value().profile, "default");
  // Spot checks against tests/reference-values.md §A: Labella 2x0.005 = 79.20, Li 6x0.02 = 83.16.
  bool labella = false, li = false;
  for (const TargetCell& c : sim.value().cells) {
    if (c.size == 2 && c.prey_probability == 0.005 && c.strategy == "labella") {
      EXPECT_DOUBLE_EQ(c.capture_percent, 79.20);
      labella = true;
    }
    if (c.size == 6 && c.prey_probability == 0.02 && c.strategy == "li") {
      EXPECT_DOUBLE_EQ(c.capture_percent, 83.16);
      li = true;
    }
  }
  EXPECT_TRUE(labella && li);
  // sim/targets/thesis-real.toml: Table 6.5 (tests/reference-values.md §A), e.g. ALLIANCE
  // 4x0.01 74.85.
  auto real = load_targets_toml(std::string(PREYLAB_SOURCE_DIR) + "/sim/targets/thesis-real.toml");
  ASSERT_TRUE(real.ok()) << real.errors().front().to_string();
  EXPECT_EQ(real.value().cells.size(), 6u);
  EXPECT_EQ(real.value().profile, "lab");
  EXPECT_EQ(real.value().session_runs, 5);
  // The lab profile's target "at least 5 of the 6 Table 6.5 cells within 10 points"
  // (docs/calibration.md) is a term of the file, so every check reports it.
  const auto within =
      std::find_if(real.value().conclusions.begin(), real.value().conclusions.end(),
                   [](const Conclusion& c) { return c.kind == ConclusionKind::cells_within; });
  ASSERT_NE(within, real.value().conclusions.end());
  EXPECT_EQ(within->at_least, 5);
  EXPECT_DOUBLE_EQ(within->points, 10.0);
  // Both keep the thesis' min_delay = 45 s (§5.2) within the project's ± 5 s as a constraint.
  for (const Targets* t : {&sim.value(), &real.value()}) {
    ASSERT_TRUE(t->min_delay.has_value()) << t->name;
    EXPECT_DOUBLE_EQ(t->min_delay->target_s, 45.0);
    EXPECT_DOUBLE_EQ(t->min_delay->tolerance_s, 5.0);
  }
  for (const char* space : {"space-default.toml", "space-lab.toml"}) {
    auto prior = load_space_toml(std::string(PREYLAB_SOURCE_DIR) + "/sim/targets/" + space);
    ASSERT_TRUE(prior.ok()) << space;
    EXPECT_GE(prior.value().dimension(), 5u) << space;
  }
}

TEST(Targets, ErrorsNameFileAndLine) {
  auto bad = parse_targets_toml(
      "name = \"x\"\n[[capture]]\nsize = 2\nprey_probability = 0.01\n"
      "labella = 170.0\n",
      "t.toml");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.errors().front().where.file, "t.toml");
  EXPECT_EQ(bad.errors().front().where.line, 5);
  EXPECT_NE(bad.errors().front().message.find("[0, 100]"), std::string::npos);

  // Not a full grid: 4x0.01 has no alliance target.
  auto hole = parse_targets_toml(
      "[[capture]]\nsize = 2\nprey_probability = 0.01\nlabella = 1.0\nalliance = 2.0\n"
      "[[capture]]\nsize = 4\nprey_probability = 0.01\nlabella = 1.0\n",
      "t.toml");
  ASSERT_FALSE(hole.ok());
  EXPECT_NE(hole.errors().front().message.find("missing capture target 4x0.01 alliance"),
            std::string::npos);

  auto strategy = parse_targets_toml(
      "[[capture]]\nsize = 2\nprey_probability = 0.01\nnobody = 1.0\n", "t.toml");
  ASSERT_FALSE(strategy.ok());
  EXPECT_EQ(strategy.errors().front().where.line, 4);
}

TEST(Targets, MinDelayConstrainsThePrior) {
  auto targets = parse_targets_toml(
      std::string(kSmallTargets) + "[min_delay]\ntarget_s = 45.0\ntolerance_s = 5.0\n", "t.toml");
  ASSERT_TRUE(targets.ok()) << targets.errors().front().to_string();
  auto space = parse_space_toml("[carry_speed_cm_s]\nlow = 0.3\nhigh = 1.5\n", "s.toml");
  ASSERT_TRUE(space.ok());
  const Prior prior = constrained_prior(space.value(), targets.value(), sim::WorldParams{});
  ASSERT_TRUE(static_cast<bool>(prior.constraint));
  // The shipped default world keeps min_delay (tests/sim/world_test.cpp); a robot carrying at
  // a third of that speed takes far longer than 50 s over the same ~12 cm and the approach.
  EXPECT_TRUE(prior.contains({sim::WorldParams{}.carry_speed_cm_s}));
  EXPECT_FALSE(prior.contains({0.3}));
  // Without [min_delay] the prior is the box alone.
  auto plain = parse_targets_toml(kSmallTargets, "t.toml");
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(static_cast<bool>(
      constrained_prior(space.value(), plain.value(), sim::WorldParams{}).constraint));
  auto bad =
      parse_targets_toml(std::string(kSmallTargets) + "[min_delay]\ntarget_s = -1.0\n", "t.toml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.errors().front().message.find("[min_delay]"), std::string::npos);
  EXPECT_EQ(bad.errors().front().where.line, 16);  // the [min_delay] header
}

TEST(Space, OnlyAssumedParametersMayBeFitted) {
  auto thesis = parse_space_toml("[search_timeout_s]\nlow = 100.0\nhigh = 300.0\n", "s.toml");
  ASSERT_FALSE(thesis.ok());
  EXPECT_NE(thesis.errors().front().message.find("given by the thesis"), std::string::npos);
  EXPECT_EQ(thesis.errors().front().where.line, 1);
  auto unknown = parse_space_toml("[warp_drive]\nlow = 1.0\nhigh = 2.0\n", "s.toml");
  ASSERT_FALSE(unknown.ok());
  auto empty_range = parse_space_toml("[carry_speed_cm_s]\nlow = 2.0\nhigh = 1.0\n", "s.toml");
  ASSERT_FALSE(empty_range.ok());
  auto good = parse_space_toml("[carry_speed_cm_s]\nlow = 0.5\nhigh = 1.5\n", "s.toml");
  ASSERT_TRUE(good.ok());
  const sim::WorldParams p = apply_theta(sim::WorldParams{}, good.value(), {1.25});
  EXPECT_DOUBLE_EQ(p.carry_speed_cm_s, 1.25);
  EXPECT_DOUBLE_EQ(p.search_speed_cm_s, sim::WorldParams{}.search_speed_cm_s);
}

sim::CampaignRow row(const std::string& strategy, int run, int appeared, int captured,
                     double efficiency) {
  sim::CampaignRow r;
  r.task.setup.colony_size = 2;
  r.task.setup.prey_probability = 0.01;
  r.task.strategy = strategy;
  r.task.run_index = run;
  r.appeared_prey = appeared;
  r.captured_prey = captured;
  r.efficiency_prey_per_duty_h = efficiency;
  return r;
}

TEST(Distance, CaptureCellsAndConclusions) {
  auto targets = parse_targets_toml(kSmallTargets, "small.toml");
  ASSERT_TRUE(targets.ok());
  // Labella captures 14/20 = 70 % (on target), ALLIANCE 10/20 = 50 % (+10 points).
  std::vector<sim::CampaignRow> rows = {
      row("labella", 0, 10, 7, 5.0), row("alliance", 0, 10, 5, 6.0), row("labella", 1, 10, 7, 5.0),
      row("alliance", 1, 10, 5, 6.0)};
  const ModelStatistics s = statistics_from_rows(targets.value(), rows);
  ASSERT_EQ(s.capture.size(), 2u);
  // Cells come in the order of the file's keys as TOML tables keep them (sorted).
  const std::size_t lab = targets.value().cells[0].strategy == "labella" ? 0 : 1;
  const std::size_t all = 1 - lab;
  EXPECT_DOUBLE_EQ(s.capture[lab], 70.0);
  EXPECT_DOUBLE_EQ(s.capture[all], 50.0);
  EXPECT_DOUBLE_EQ(s.efficiency[all], 6.0);
  EXPECT_TRUE(s.conclusion_holds[0]);  // ALLIANCE lowest
  EXPECT_DOUBLE_EQ(s.conclusion_value[0], 1.0);
  // Two blocks, both +2 captured for Labella: exact two-sided p = 2 * 1/4 = 0.5 >= 0.05.
  EXPECT_DOUBLE_EQ(s.conclusion_value[1], 0.5);
  EXPECT_TRUE(s.conclusion_holds[1]);
  // RMS of (0, 10/5) = sqrt(2); every conclusion holds.
  EXPECT_NEAR(distance(targets.value(), s), std::sqrt(2.0), 1e-12);

  // ALLIANCE now captures 90 % (+50 points), more than Labella: the ordering fails and costs
  // its weight (1); the two blocks differ by -2 each: two-sided p = 0.5 still holds.
  rows[1].captured_prey = rows[3].captured_prey = 9;
  const ModelStatistics t = statistics_from_rows(targets.value(), rows);
  EXPECT_FALSE(t.conclusion_holds[0]);
  EXPECT_NEAR(distance(targets.value(), t), std::sqrt((0.0 + 100.0) / 2.0) + 1.0, 1e-12);

  // Sessions: only replicate 1.
  const ModelStatistics one = statistics_from_rows(targets.value(), rows, 1, 2);
  rows[1].captured_prey = 1;  // replicate 0 only
  const ModelStatistics only1 = statistics_from_rows(targets.value(), rows, 1, 2);
  EXPECT_DOUBLE_EQ(only1.capture[lab], 70.0);
  EXPECT_DOUBLE_EQ(only1.capture[all], 90.0);
  EXPECT_DOUBLE_EQ(one.capture[all], 90.0);
}

TEST(Distance, CellsWithinCountsCellsAndIsGraded) {
  // The small targets plus "both cells within 5 points", weight 1.
  const std::string text = std::string(kSmallTargets) +
                           "[[conclusion]]\nkind = \"cells_within\"\npoints = 5.0\n"
                           "at_least = 2\n";
  auto targets = parse_targets_toml(text, "small.toml");
  ASSERT_TRUE(targets.ok()) << targets.errors().front().to_string();
  EXPECT_EQ(targets.value().conclusions[2].at_least, 2);
  // Labella 70 % (on target), ALLIANCE 50 % (+10): one cell of two within 5 points.
  std::vector<sim::CampaignRow> rows = {
      row("labella", 0, 10, 7, 5.0), row("alliance", 0, 10, 5, 6.0), row("labella", 1, 10, 7, 5.0),
      row("alliance", 1, 10, 5, 6.0)};
  const ModelStatistics s = statistics_from_rows(targets.value(), rows);
  EXPECT_DOUBLE_EQ(s.conclusion_value[2], 1.0);
  EXPECT_FALSE(s.conclusion_holds[2]);
  // RMS sqrt(2) as in CaptureCellsAndConclusions, plus 1 × (1 − 1/2) for the cell short.
  EXPECT_NEAR(distance(targets.value(), s), std::sqrt(2.0) + 0.5, 1e-12);
  // ALLIANCE 45 % (+5 exactly): within, so both cells count and nothing is added.
  rows[1].captured_prey = 4;
  const ModelStatistics t = statistics_from_rows(targets.value(), rows);
  EXPECT_DOUBLE_EQ(t.conclusion_value[2], 2.0);
  EXPECT_TRUE(t.conclusion_holds[2]);
  EXPECT_NEAR(distance(targets.value(), t), std::sqrt((0.0 + 1.0) / 2.0), 1e-12);
  // Without at_least every cell of the scope must be within; more than the scope holds is an error.
  auto every = parse_targets_toml(
      std::string(kSmallTargets) + "[[conclusion]]\nkind = \"cells_within\"\n", "small.toml");
  ASSERT_TRUE(every.ok());
  EXPECT_EQ(every.value().conclusions[2].at_least, 2);
  EXPECT_DOUBLE_EQ(every.value().conclusions[2].points, 10.0);
  auto too_many = parse_targets_toml(
      std::string(kSmallTargets) + "[[conclusion]]\nkind = \"cells_within\"\nat_least = 3\n",
      "small.toml");
  ASSERT_FALSE(too_many.ok());
  EXPECT_NE(too_many.errors().front().to_string().find("between 1 and the 2 capture cells"),
            std::string::npos)
      << too_many.errors().front().to_string();
}

TEST(EvaluationCache, RoundTripsExactlyAndRejectsOtherCandidates) {
  std::vector<Candidate> candidates(2);
  candidates[0] = Candidate{1, 24, {0.1 + 0.2, 1.0 / 3.0}, 123456789012345ULL};
  candidates[1] = Candidate{1, 25, {2.5, 7.0}, 42};
  std::vector<Evaluation> evaluations = {Evaluation{0.7, {1.0 / 7.0, 2.0}}, Evaluation{1e300, {}}};
  const std::string text = evaluations_tsv("k1", candidates, evaluations);
  const auto back = parse_evaluations_tsv(text, "k1", candidates);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].distance, 0.7);
  EXPECT_EQ(back[0].summary[0], 1.0 / 7.0);
  EXPECT_EQ(back[1].distance, 1e300);
  EXPECT_TRUE(parse_evaluations_tsv(text, "k2", candidates).empty());  // other calibration
  auto moved = candidates;
  moved[1].theta[0] = std::nextafter(2.5, 3.0);
  EXPECT_TRUE(parse_evaluations_tsv(text, "k1", moved).empty());  // other proposal
  EXPECT_TRUE(parse_evaluations_tsv(text.substr(0, text.size() / 2), "k1", candidates).empty());
  const auto parsed = parse_candidates_tsv(candidates_tsv(candidates));
  ASSERT_EQ(parsed.size(), 2u);
  EXPECT_EQ(parsed[0].theta, candidates[0].theta);
  EXPECT_EQ(parsed[0].model_seed, candidates[0].model_seed);
}

TEST(Model, SameSeedSameStatisticsForAnyThreadCount) {
  auto targets = parse_targets_toml(kSmallTargets, "small.toml");
  ASSERT_TRUE(targets.ok());
  const auto one = simulate_design(targets.value(), sim::WorldParams{}, 2, 99, 1);
  const auto two = simulate_design(targets.value(), sim::WorldParams{}, 2, 99, 2);
  const ModelStatistics a = statistics_from_rows(targets.value(), one);
  const ModelStatistics b = statistics_from_rows(targets.value(), two);
  EXPECT_EQ(a.capture, b.capture);
  EXPECT_EQ(a.efficiency, b.efficiency);
  EXPECT_EQ(a.conclusion_value, b.conclusion_value);
}

}  // namespace
}  // namespace preylab::calibration
