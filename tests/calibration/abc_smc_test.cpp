// ABC-SMC on problems with a known posterior, its determinism and its stopping rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "calibration/abc_smc.hpp"
#include "sim/random.hpp"

namespace preylab::calibration {
namespace {

// Model: x ~ N(theta, 1), observed x = 1.5, distance |x - 1.5|. With a flat prior much wider
// than the likelihood, the ABC posterior tends to N(1.5, 1) as epsilon -> 0 (Gaussian
// location model: posterior = likelihood normalized; Marin et al. 2012, §2).
constexpr double kObserved = 1.5;

Evaluation gaussian_model(const Candidate& c) {
  sim::RandomStream rng(c.model_seed);
  const double x = c.theta[0] + rng.normal();
  return Evaluation{std::fabs(x - kObserved), {x}};
}

BatchEvaluator serial_evaluator(int* calls = nullptr) {
  return [calls](const std::vector<Candidate>& candidates) {
    if (calls != nullptr)
      ++*calls;
    std::vector<Evaluation> out;
    for (const Candidate& c : candidates)
      out.push_back(gaussian_model(c));
    return out;
  };
}

// Evaluates back to front: the result must not depend on the order of evaluation.
BatchEvaluator reversed_evaluator() {
  return [](const std::vector<Candidate>& candidates) {
    std::vector<Evaluation> out(candidates.size());
    for (std::size_t i = candidates.size(); i-- > 0;)
      out[i] = gaussian_model(candidates[i]);
    return out;
  };
}

Prior wide_prior() {
  Prior prior;
  prior.names = {"theta"};
  prior.low = {-10.0};
  prior.high = {10.0};
  return prior;
}

TEST(AbcSmc, RecoversTheGaussianPosterior) {
  AbcOptions options;
  options.population = 400;
  options.max_generations = 8;
  options.seed = 7;
  const AbcResult result = run_abc_smc(wide_prior(), options, serial_evaluator());
  ASSERT_EQ(result.generations.size(), 8u);
  const Generation& last = result.generations.back();
  double mean = 0.0, second = 0.0, total = 0.0;
  for (const Particle& p : last.particles) {
    mean += p.weight * p.theta[0];
    second += p.weight * p.theta[0] * p.theta[0];
    total += p.weight;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  const double sd = std::sqrt(second - mean * mean);
  // Posterior N(1.5, 1), plus the epsilon-kernel's spread (epsilon is small by generation 7).
  EXPECT_NEAR(mean, 1.5, 0.2);
  EXPECT_NEAR(sd, 1.0, 0.2);
  EXPECT_LT(last.epsilon, 0.1);
  // The tolerance shrinks every generation (weighted median of the previous distances).
  for (std::size_t t = 2; t < result.generations.size(); ++t)
    EXPECT_LT(result.generations[t].epsilon, result.generations[t - 1].epsilon);
  for (const Generation& g : result.generations) {
    EXPECT_GT(g.ess, 1.0);
    EXPECT_LE(g.ess, options.population + 1e-9);
    EXPECT_GT(g.acceptance, 0.0);
    EXPECT_LE(g.acceptance, 1.0);
    for (const Particle& p : g.particles)
      EXPECT_LE(p.distance, g.epsilon);
  }
}

TEST(AbcSmc, GenerationZeroIsThePriorWithEqualWeights) {
  AbcOptions options;
  options.population = 50;
  options.max_generations = 1;
  const AbcResult result = run_abc_smc(wide_prior(), options, serial_evaluator());
  ASSERT_EQ(result.generations.size(), 1u);
  for (const Particle& p : result.generations[0].particles) {
    EXPECT_DOUBLE_EQ(p.weight, 1.0 / 50.0);
    EXPECT_GE(p.theta[0], -10.0);
    EXPECT_LE(p.theta[0], 10.0);
  }
  EXPECT_NEAR(result.generations[0].ess, 50.0, 1e-9);
  EXPECT_TRUE(std::isinf(result.generations[0].epsilon));
}

TEST(AbcSmc, SameSeedSameResultForAnyBatchSizeAndOrder) {
  AbcOptions a;
  a.population = 60;
  a.max_generations = 4;
  a.seed = 3;
  AbcOptions b = a;
  const AbcResult one = run_abc_smc(wide_prior(), a, serial_evaluator());
  const AbcResult two = run_abc_smc(wide_prior(), b, reversed_evaluator());
  ASSERT_EQ(one.generations.size(), two.generations.size());
  for (std::size_t t = 0; t < one.generations.size(); ++t) {
    ASSERT_EQ(one.generations[t].particles.size(), two.generations[t].particles.size());
    EXPECT_EQ(one.generations[t].epsilon, two.generations[t].epsilon);
    for (std::size_t i = 0; i < one.generations[t].particles.size(); ++i) {
      EXPECT_EQ(one.generations[t].particles[i].theta, two.generations[t].particles[i].theta);
      EXPECT_EQ(one.generations[t].particles[i].weight, two.generations[t].particles[i].weight);
    }
  }
  // Another seed gives another sample.
  AbcOptions c = a;
  c.seed = 4;
  const AbcResult three = run_abc_smc(wide_prior(), c, serial_evaluator());
  EXPECT_NE(one.generations.back().particles[0].theta, three.generations.back().particles[0].theta);
}

TEST(AbcSmc, BudgetKeepsOnlyCompleteGenerations) {
  AbcOptions options;
  options.population = 20;
  options.max_generations = 10;
  options.budget = 70;  // generation 0 (20) + some of 1..: never a half generation in the result
  int calls = 0;
  const AbcResult result = run_abc_smc(wide_prior(), options, serial_evaluator(&calls));
  EXPECT_LE(result.evaluations, 70u);
  EXPECT_NE(result.stop_reason.find("budget"), std::string::npos);
  ASSERT_GE(result.generations.size(), 1u);
  for (const Generation& g : result.generations)
    EXPECT_EQ(g.particles.size(), 20u);
}

// Distance of (a, b) to the point (a0, b0), b measured in units of b_scale.
BatchEvaluator distance_to_point(double a0, double b0, double b_scale) {
  return [=](const std::vector<Candidate>& candidates) {
    std::vector<Evaluation> out;
    for (const Candidate& c : candidates)
      out.push_back(Evaluation{std::hypot(c.theta[0] - a0, (c.theta[1] - b0) / b_scale), {}});
    return out;
  };
}

TEST(AbcSmc, ProposalsStayInsideThePrior) {
  Prior prior;
  prior.names = {"a", "b"};
  prior.low = {0.0, 10.0};
  prior.high = {1.0, 20.0};
  AbcOptions options;
  options.population = 40;
  options.max_generations = 4;
  // Target at the corner of the box: the kernel often steps outside and must redraw.
  const AbcResult result = run_abc_smc(prior, options, distance_to_point(1.0, 10.0, 10.0));
  for (const Generation& g : result.generations)
    for (const Particle& p : g.particles)
      EXPECT_TRUE(prior.contains(p.theta));
  EXPECT_LT(result.generations.back().epsilon, result.generations[1].epsilon);
}

TEST(AbcSmc, ConstraintTruncatesThePriorInEveryGeneration) {
  // A prior truncated by a constraint (as min_delay truncates the world's space): generation 0
  // and every later one hold only points that satisfy it, and the constraint never sees a
  // point outside the box.
  Prior prior;
  prior.names = {"a", "b"};
  prior.low = {0.0, 0.0};
  prior.high = {1.0, 1.0};
  prior.constraint = [](const std::vector<double>& theta) {
    EXPECT_TRUE(theta[0] >= 0.0 && theta[0] <= 1.0 && theta[1] >= 0.0 && theta[1] <= 1.0);
    return theta[0] + theta[1] <= 1.0;
  };
  AbcOptions options;
  options.population = 40;
  options.max_generations = 3;
  // The unconstrained optimum (1, 1) lies outside: the posterior piles up on the boundary.
  const AbcResult result = run_abc_smc(prior, options, distance_to_point(1.0, 1.0, 1.0));
  ASSERT_EQ(result.generations.size(), 3u);
  for (const Generation& g : result.generations)
    for (const Particle& p : g.particles)
      EXPECT_LE(p.theta[0] + p.theta[1], 1.0);
  // Generation 0 is the truncated prior: equal weights.
  for (const Particle& p : result.generations[0].particles)
    EXPECT_DOUBLE_EQ(p.weight, 1.0 / 40.0);
  double mean_sum = 0.0;
  for (const Particle& p : result.generations.back().particles)
    mean_sum += p.weight * (p.theta[0] + p.theta[1]);
  EXPECT_GT(mean_sum, 0.8);  // pushed towards the boundary a + b = 1
}

TEST(AbcSmc, WeightedQuantileAndEss) {
  // Equal weights: the midpoint rule gives the median of an odd sample exactly.
  EXPECT_DOUBLE_EQ(weighted_quantile({3, 1, 2}, {1, 1, 1}, 0.5), 2.0);
  // A heavy point pulls the median towards it: midpoints at cumulative 1/24, 3/24, 14/24;
  // 0.5 lies between 2 (0.125) and 3 (0.5833): 2 + 0.375 / 0.4583.
  EXPECT_NEAR(weighted_quantile({1, 2, 3}, {1, 1, 10}, 0.5), 2.0 + 0.375 / (14.0 / 24 - 3.0 / 24),
              1e-12);
  // Halfway between the midpoints of 1 (cum 0.25) and 2 (cum 0.75).
  EXPECT_DOUBLE_EQ(weighted_quantile({1, 2}, {1, 1}, 0.5), 1.5);
  EXPECT_DOUBLE_EQ(effective_sample_size({0.25, 0.25, 0.25, 0.25}), 4.0);
  EXPECT_DOUBLE_EQ(effective_sample_size({1.0, 0.0, 0.0}), 1.0);
}

TEST(AbcSmc, HeldOutSeedsAreApartFromFittingSeeds) {
  AbcOptions options;
  options.population = 30;
  options.max_generations = 3;
  options.seed = 5;
  const AbcResult result = run_abc_smc(wide_prior(), options, serial_evaluator());
  for (int k = 0; k < 10; ++k) {
    const std::uint64_t seed = held_out_seed(5, k);
    for (const Generation& g : result.generations)
      for (const Particle& p : g.particles)
        EXPECT_NE(p.model_seed, seed);
  }
  EXPECT_NE(held_out_seed(5, 0), held_out_seed(5, 1));
}

}  // namespace
}  // namespace preylab::calibration
