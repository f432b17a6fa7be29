// ABC-SMC on problems with a known posterior, its determinism and its stopping rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>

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

// N particles, at most `generations` generations, the fit's seed (AbcOptions' default: 1).
AbcOptions abc_options(int population, int generations, std::uint64_t seed = AbcOptions{}.seed) {
  AbcOptions options;
  options.population = population;
  options.max_generations = generations;
  options.seed = seed;
  return options;
}

TEST(AbcSmc, RecoversTheGaussianPosterior) {
  const AbcOptions options = abc_options(400, 8, 7);
  const AbcResult result = run_abc_smc(wide_prior(), options, serial_evaluator()).value();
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
  const AbcOptions options = abc_options(50, 1);
  const AbcResult result = run_abc_smc(wide_prior(), options, serial_evaluator()).value();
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
  const AbcResult one = run_abc_smc(wide_prior(), a, serial_evaluator()).value();
  const AbcResult two = run_abc_smc(wide_prior(), b, reversed_evaluator()).value();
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
  const AbcResult three = run_abc_smc(wide_prior(), c, serial_evaluator()).value();
  EXPECT_NE(one.generations.back().particles[0].theta, three.generations.back().particles[0].theta);
}

TEST(AbcSmc, BudgetKeepsOnlyCompleteGenerations) {
  AbcOptions options = abc_options(20, 10);
  options.budget = 70;  // generation 0 (20) + some of 1..: never a half generation in the result
  int calls = 0;
  const AbcResult result = run_abc_smc(wide_prior(), options, serial_evaluator(&calls)).value();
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
  const AbcOptions options = abc_options(40, 4);
  // Target at the corner of the box: the kernel often steps outside and must redraw.
  const AbcResult result = run_abc_smc(prior, options, distance_to_point(1.0, 10.0, 10.0)).value();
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
  const AbcOptions options = abc_options(40, 3);
  // The unconstrained optimum (1, 1) lies outside: the posterior piles up on the boundary.
  const AbcResult result = run_abc_smc(prior, options, distance_to_point(1.0, 1.0, 1.0)).value();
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

TEST(AbcSmc, AConstraintNoDrawSatisfiesIsAnInputError) {
  // A space and a constraint that exclude each other (a min_delay tolerance no world of the
  // space meets) are the user's input, refused as a value before any evaluation.
  Prior prior;
  prior.names = {"a"};
  prior.low = {0.0};
  prior.high = {1.0};
  prior.constraint = [](const std::vector<double>&) { return false; };
  int calls = 0;
  const core::Expected<AbcResult> result =
      run_abc_smc(prior, abc_options(4, 2), serial_evaluator(&calls));
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.errors().front().code, "prior-constraint-infeasible");
  EXPECT_EQ(calls, 0);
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
  const AbcOptions options = abc_options(30, 3, 5);
  const AbcResult result = run_abc_smc(wide_prior(), options, serial_evaluator()).value();
  for (int k = 0; k < 10; ++k) {
    const std::uint64_t seed = held_out_seed(5, k);
    for (const Generation& g : result.generations)
      for (const Particle& p : g.particles)
        EXPECT_NE(p.model_seed, seed);
  }
  EXPECT_NE(held_out_seed(5, 0), held_out_seed(5, 1));
}

// ---- The perturbation kernels and the importance weights, by hand (1-D).
// Two previous particles θ = 0 (weight 1/4, distance 0.1) and θ = 1 (weight 3/4, distance 0.3).
// Weighted mean m = 0.75, biased weighted variance C = 1/4·0.75² + 3/4·0.25² = 0.1875.
std::vector<Particle> two_particles() {
  Particle a, b;
  a.theta = {0.0};
  a.weight = 0.25;
  a.distance = 0.1;
  b.theta = {1.0};
  b.weight = 0.75;
  b.distance = 0.3;
  return {a, b};
}

double normal_pdf(double x, double mean, double variance) {
  return std::exp(-0.5 * (x - mean) * (x - mean) / variance) /
         std::sqrt(2.0 * std::numbers::pi * variance);
}

TEST(AbcKernel, CovariancesByHand) {
  const std::vector<Particle> previous = two_particles();
  // Filippi et al. 2013 (eq. 8): Σ = Σ_i Σ_k w_i w̃_k (θ̃_k − θ_i)². Tolerance 0.2 keeps only
  // θ̃ = 0 (w̃ = 1): Σ = 1/4·0² + 3/4·1² = 0.75. Tolerance 0.5 keeps both (w̃ = w):
  // Σ = 2 C = 0.375.
  EXPECT_NEAR(PerturbationKernel(KernelKind::global, previous, 0.2).covariance(0)[0], 0.75, 1e-12);
  EXPECT_NEAR(PerturbationKernel(KernelKind::global, previous, 0.5).covariance(0)[0], 0.375, 1e-12);
  // OLCM (Filippi et al. 2013, §4.2), tolerance 0.5: Σ_i = Σ_k w_k (θ_k − θ_i)²:
  // Σ_0 = 3/4·1 = 0.75, Σ_1 = 1/4·1 = 0.25.
  const PerturbationKernel local(KernelKind::local, previous, 0.5);
  EXPECT_NEAR(local.covariance(0)[0], 0.75, 1e-12);
  EXPECT_NEAR(local.covariance(1)[0], 0.25, 1e-12);
  // pyABC MultivariateNormalTransition: unbiased weighted variance C / (1 − Σw²) = 0.1875 /
  // 0.375 = 0.5, times Silverman's h² = (4 / (n (d + 2)))^(2 / (d + 4)) with d = 1 and
  // n = ESS = 1 / Σw² = 1.6 (pyABC) or n = 2 (the population size).
  EXPECT_NEAR(PerturbationKernel(KernelKind::silverman, previous, 0.5).covariance(0)[0],
              0.5 * std::pow(4.0 / (1.6 * 3.0), 0.4), 1e-12);
  EXPECT_NEAR(PerturbationKernel(KernelKind::silverman_n, previous, 0.5).covariance(0)[0],
              0.5 * std::pow(4.0 / (2.0 * 3.0), 0.4), 1e-12);
}

TEST(AbcKernel, ImportanceWeightsByHand) {
  const std::vector<Particle> previous = two_particles();
  // Local kernel (components of different variance, so the normal constants matter):
  // q(θ) = 1/4 N(θ; 0, 0.75) + 3/4 N(θ; 1, 0.25); prior uniform, so w ∝ 1 / q.
  const PerturbationKernel local(KernelKind::local, previous, 0.5);
  const auto q = [](double x) {
    return 0.25 * normal_pdf(x, 0, 0.75) + 0.75 * normal_pdf(x, 1, 0.25);
  };
  EXPECT_NEAR(local.log_density({0.3}), std::log(q(0.3)), 1e-12);
  EXPECT_NEAR(local.log_density({-2.0}), std::log(q(-2.0)), 1e-12);
  const std::vector<double> w = importance_weights(local, {{0.3}, {0.9}, {-2.0}});
  const double sum = 1 / q(0.3) + 1 / q(0.9) + 1 / q(-2.0);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_NEAR(w[0], 1 / q(0.3) / sum, 1e-12);
  EXPECT_NEAR(w[1], 1 / q(0.9) / sum, 1e-12);
  EXPECT_NEAR(w[2], 1 / q(-2.0) / sum, 1e-12);
  // Global kernel, one Σ = 0.375: q(θ) = 1/4 N(θ; 0, 0.375) + 3/4 N(θ; 1, 0.375).
  const PerturbationKernel global(KernelKind::global, previous, 0.5);
  const auto g = [](double x) {
    return 0.25 * normal_pdf(x, 0, 0.375) + 0.75 * normal_pdf(x, 1, 0.375);
  };
  EXPECT_NEAR(global.log_density({0.3}), std::log(g(0.3)), 1e-12);
  const std::vector<double> v = importance_weights(global, {{0.3}, {0.9}});
  EXPECT_NEAR(v[0], (1 / g(0.3)) / (1 / g(0.3) + 1 / g(0.9)), 1e-12);
}

class AbcKernelKinds : public ::testing::TestWithParam<KernelKind> {};

TEST_P(AbcKernelKinds, ProposesFromTheDensityItWeighsWith) {
  // The kernel's draws must follow the mixture whose density the weights divide by: mean
  // Σ w_j θ_j = 0.75, variance Σ w_j (Σ_j + θ_j²) − 0.75². 40 000 draws, a prior far wider than
  // the kernel (no truncation): the sample mean's standard error is below 0.005.
  const std::vector<Particle> previous = two_particles();
  const PerturbationKernel kernel(GetParam(), previous, 0.5);
  Prior prior;
  prior.names = {"x"};
  prior.low = {-100.0};
  prior.high = {100.0};
  double expected_second = 0.0;
  for (std::size_t j = 0; j < previous.size(); ++j)
    expected_second += previous[j].weight *
                       (kernel.covariance(j)[0] + previous[j].theta[0] * previous[j].theta[0]);
  const int n = 40000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    sim::RandomStream rng(sim::derive_key(11, static_cast<std::uint64_t>(i)));
    const double x = kernel.propose(prior, rng)[0];
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.75, 0.02);
  EXPECT_NEAR(sum2 / n - mean * mean, expected_second - 0.75 * 0.75, 0.03);
}

TEST_P(AbcKernelKinds, MatchesTheAnalyticAbcPosterior) {
  // x ~ N(θ, 1), observed 1.5, distance |x − 1.5|, prior U(−10, 10): the ABC posterior at
  // tolerance ε is the law of 1.5 − Z + V, Z ~ N(0, 1), V ~ U(−ε, ε) (the prior's truncation
  // at ±10 is negligible), so mean 1.5 and variance 1 + ε² / 3 (Marin et al. 2012, §2; the
  // variance of a sum of independent variables). Unweighted particles (no importance
  // correction) or a density other than the proposing one give a clearly narrower sd.
  AbcOptions options = abc_options(2000, 5, 3);
  options.kernel = GetParam();
  const AbcResult result = run_abc_smc(wide_prior(), options, serial_evaluator()).value();
  ASSERT_EQ(result.generations.size(), 5u);
  for (std::size_t t = 1; t < result.generations.size(); ++t) {
    const Generation& g = result.generations[t];
    double mean = 0.0, second = 0.0;
    for (const Particle& p : g.particles) {
      mean += p.weight * p.theta[0];
      second += p.weight * p.theta[0] * p.theta[0];
    }
    const double sd = std::sqrt(second - mean * mean);
    const double expected_sd = std::sqrt(1.0 + g.epsilon * g.epsilon / 3.0);
    // Standard errors at ESS ≥ 500: mean ≤ sd / √500 ≈ 0.05, sd ≈ sd / √1000 ≈ 0.035.
    ASSERT_GT(g.ess, 500.0) << "generation " << t;
    EXPECT_NEAR(mean, 1.5, 0.15) << "generation " << t;
    EXPECT_NEAR(sd, expected_sd, 0.1 * expected_sd) << "generation " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(All, AbcKernelKinds,
                         ::testing::Values(KernelKind::global, KernelKind::local,
                                           KernelKind::silverman, KernelKind::silverman_n),
                         [](const ::testing::TestParamInfo<KernelKind>& param_info) {
                           std::string name = kernel_name(param_info.param);
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(AbcKernel, NamesRoundTrip) {
  for (KernelKind k :
       {KernelKind::global, KernelKind::local, KernelKind::silverman, KernelKind::silverman_n}) {
    KernelKind parsed = KernelKind::global;
    ASSERT_TRUE(parse_kernel(kernel_name(k), parsed));
    EXPECT_EQ(parsed, k);
  }
  KernelKind unused = KernelKind::global;
  EXPECT_FALSE(parse_kernel("gaussian", unused));
}

}  // namespace
}  // namespace preylab::calibration
