#pragma once
// Approximate Bayesian computation by sequential Monte Carlo (ABC-SMC; Toni et al. 2009, Beaumont
// et al. 2009), following the defaults of pyABC (Klinger et al. 2018):
//   - generation 0 samples the prior and accepts every particle (epsilon = infinity);
//   - the tolerance of generation t is the weighted median (quantile `alpha`, pyABC's
//     QuantileEpsilon) of the previous population's distances;
//   - proposals: pick a particle of generation t-1 by weight, perturb it with a multivariate
//     normal kernel whose covariance is the weighted sample covariance times Silverman's factor
//     squared, h = (4 / (n (d + 2)))^(1 / (d + 4)) (pyABC's MultivariateNormalTransition);
//     proposals outside the prior's support (box and constraint) are redrawn before any
//     simulation;
//   - importance weight of an accepted particle: prior(θ) / Σ_j w_j K(θ | θ_j);
//   - effective sample size ESS = (Σ w)² / Σ w².
// Written here because no Debian 12 package offers ABC-SMC for C++.
//
// Determinism: candidate j of generation t draws everything (ancestor, perturbation, model
// seed) from its own counter-based stream keyed by (seed, t, j). Candidates are evaluated in
// fixed-size batches and the first N accepted in index order form the population, so the
// result is the same for any thread count, executor or batch schedule. Resuming = running again
// with the same seed while a cache returns the evaluations already made.
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace preylab::calibration {

// Independent uniform priors on a box, optionally truncated by a constraint (a measured
// property the world must keep, e.g. min_delay): the prior is uniform on {box ∩ constraint}.
// Draws outside it are redrawn before any simulation. The constraint must be a pure function
// of theta (determinism).
struct Prior {
  std::vector<std::string> names;
  std::vector<double> low, high;
  std::function<bool(const std::vector<double>&)> constraint;  // empty = none
  [[nodiscard]] std::size_t dimension() const { return names.size(); }
  [[nodiscard]] bool in_box(const std::vector<double>& theta) const;
  [[nodiscard]] bool contains(const std::vector<double>& theta) const;
};

struct AbcOptions {
  int population = 40;  // N particles per generation
  int batch = 0;        // candidates evaluated together (0 = population)
  int max_generations = 8;
  double alpha = 0.5;            // epsilon quantile of the previous distances
  double min_epsilon = 0.0;      // stop once epsilon <= this
  double min_acceptance = 0.02;  // stop after a generation accepting less than this
  std::uint64_t budget = 0;      // most model evaluations (0 = unlimited)
  std::uint64_t seed = 1;
};

struct Candidate {
  int generation = 0;
  int index = 0;              // within the generation
  std::vector<double> theta;  // in Prior order
  std::uint64_t model_seed = 0;
};

struct Evaluation {
  double distance = std::numeric_limits<double>::infinity();
  std::vector<double> summary;  // model statistics, kept for the report (may be empty)
};

// Evaluates a batch; must return one Evaluation per candidate, in order. May throw.
using BatchEvaluator = std::function<std::vector<Evaluation>(const std::vector<Candidate>&)>;

struct Particle {
  std::vector<double> theta;
  double weight = 0.0;  // normalized within the generation
  double distance = 0.0;
  int candidate = 0;  // index of the candidate it came from
  std::uint64_t model_seed = 0;
  std::vector<double> summary;
};

struct Generation {
  int t = 0;
  double epsilon = std::numeric_limits<double>::infinity();
  std::vector<Particle> particles;
  int evaluated = 0;        // candidates simulated
  double acceptance = 0.0;  // N / candidates needed to reach the N-th accepted one
  double ess = 0.0;
  double wall_s = 0.0;
};

struct AbcResult {
  std::vector<Generation> generations;  // complete generations only
  std::uint64_t evaluations = 0;        // including those of an unfinished last generation
  std::string stop_reason;
};

// Called after each complete generation (progress, checkpoints).
using GenerationCallback = std::function<void(const Generation&)>;

[[nodiscard]] AbcResult run_abc_smc(const Prior& prior, const AbcOptions& options,
                                    const BatchEvaluator& evaluate,
                                    const GenerationCallback& on_generation = {});

// Weighted quantile (linear in the cumulative weight, as pyABC's weighted_quantile).
[[nodiscard]] double weighted_quantile(std::vector<double> values, std::vector<double> weights,
                                       double alpha);
[[nodiscard]] double effective_sample_size(const std::vector<double>& weights);

// The model seed of a held-out replicate k: a stream apart from every fitting seed.
[[nodiscard]] std::uint64_t held_out_seed(std::uint64_t seed, int k);

}  // namespace preylab::calibration
