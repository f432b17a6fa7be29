#pragma once
// Approximate Bayesian computation by sequential Monte Carlo (ABC-SMC; Toni et al. 2009, Beaumont
// et al. 2009), following the defaults of pyABC (Klinger et al. 2018):
//   - generation 0 samples the prior and accepts every particle (epsilon = infinity);
//   - the tolerance of generation t is the weighted median (quantile `alpha`, pyABC's
//     QuantileEpsilon) of the previous population's distances;
//   - proposals: pick a particle j of generation t-1 by weight, perturb it with a multivariate
//     normal kernel N(θ_j, Σ_j) (KernelKind: one Σ for all, or one per particle); proposals
//     outside the prior's support (box and constraint) are redrawn, ancestor included, before
//     any simulation, so the proposal density is the kernel mixture truncated to the support
//     with ONE normalising constant shared by every proposal;
//   - importance weight of an accepted particle: prior(θ) / Σ_j w_j N(θ | θ_j, Σ_j), with the
//     kernel that proposed it;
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
#include <memory>
#include <string>
#include <vector>

#include "core/diagnostic.hpp"

namespace preylab::sim {
class RandomStream;
}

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

// The perturbation kernel (docs/calibration.md, Method). Notation: previous particles θ_i with
// weights w_i; among them the θ̃_k already within the new tolerance, weights w̃_k renormalised.
enum class KernelKind {
  // Filippi et al. 2013 (eq. 8), the KL-optimal multivariate normal kernel: one Σ for all,
  // Σ = Σ_i Σ_k w_i w̃_k (θ̃_k − θ_i)(θ̃_k − θ_i)ᵀ (about twice the weighted covariance, as
  // Beaumont et al. 2009 when the tolerance changes little).
  global,
  // Filippi et al. 2013's optimal local covariance matrix (OLCM): particle i perturbs with
  // Σ_i = Σ_k w̃_k (θ̃_k − θ_i)(θ̃_k − θ_i)ᵀ.
  local,
  // pyABC's MultivariateNormalTransition: Σ = h² × the weighted sample covariance, Silverman's
  // h = (4 / (n (d + 2)))^(1 / (d + 4)) with n = the previous population's ESS.
  silverman,
  // As silverman but with n = the population size: the kernel the shipped profiles were fitted
  // with; kept so they can be reproduced.
  silverman_n,
};
[[nodiscard]] std::string kernel_name(KernelKind kind);
// "global", "local", "silverman", "silverman-n"; false for anything else.
[[nodiscard]] bool parse_kernel(const std::string& name, KernelKind& kind);

struct AbcOptions {
  int population = 40;  // N particles per generation
  int batch = 0;        // candidates evaluated together (0 = population)
  int max_generations = 8;
  double alpha = 0.5;            // epsilon quantile of the previous distances
  double min_epsilon = 0.0;      // stop once epsilon <= this
  double min_acceptance = 0.02;  // stop after a generation accepting less than this
  std::uint64_t budget = 0;      // most model evaluations (0 = unlimited)
  std::uint64_t seed = 1;
  KernelKind kernel = KernelKind::global;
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
// Called after each batch: generation t, candidates evaluated in it so far, accepted so far.
using BatchCallback = std::function<void(int t, int evaluated, int accepted)>;

// Fails (an input error, no file) when the prior's constraint holds for no draw of the space.
[[nodiscard]] core::Expected<AbcResult> run_abc_smc(const Prior& prior, const AbcOptions& options,
                                                    const BatchEvaluator& evaluate,
                                                    const GenerationCallback& on_generation = {},
                                                    const BatchCallback& on_batch = {});

// The proposal of one generation t >= 1: the mixture Σ_j w_j N(θ_j, Σ_j) over the previous
// population (weights normalised), fitted once per generation.
class PerturbationKernel {
 public:
  // `previous` = generation t−1 (weights summing to 1); `epsilon` = generation t's tolerance
  // (Filippi et al.'s kernels use the previous particles within it).
  PerturbationKernel(KernelKind kind, const std::vector<Particle>& previous, double epsilon);
  // One proposal inside the prior's support: ancestor by weight, then its normal step; both
  // drawn again when the point falls outside (so one normalising constant serves every θ).
  [[nodiscard]] std::vector<double> propose(const Prior& prior, sim::RandomStream& rng) const;
  // log Σ_j w_j N(θ | θ_j, Σ_j), the full normal densities (Σ_j may differ between j).
  [[nodiscard]] double log_density(const std::vector<double>& theta) const;
  // The same without a constant shared by every θ (the normal's constant when Σ_j is one Σ).
  [[nodiscard]] double log_density_but_shared_constant(const std::vector<double>& theta) const;
  // Σ_j, row-major d × d (tests, diagnostics).
  [[nodiscard]] std::vector<double> covariance(std::size_t j) const;
  [[nodiscard]] std::size_t components() const;
  struct Component;  // one normal of the mixture (defined in abc_smc.cpp)

 private:
  std::vector<double> weights_, cumulative_;
  std::vector<std::vector<double>> centres_;
  std::shared_ptr<const std::vector<Component>> components_;
};

// Normalised importance weights of accepted points θ_i proposed by `kernel`, under a prior
// uniform on its support: w_i ∝ prior(θ_i) / q(θ_i), q = kernel.log_density (computed in logs).
[[nodiscard]] std::vector<double> importance_weights(
    const PerturbationKernel& kernel, const std::vector<std::vector<double>>& accepted);

// Weighted quantile (linear in the cumulative weight, as pyABC's weighted_quantile).
[[nodiscard]] double weighted_quantile(std::vector<double> values, std::vector<double> weights,
                                       double alpha);
[[nodiscard]] double effective_sample_size(const std::vector<double>& weights);

// The model seed of a held-out replicate k: a stream apart from every fitting seed.
[[nodiscard]] std::uint64_t held_out_seed(std::uint64_t seed, int k);

}  // namespace preylab::calibration
