#include "calibration/abc_smc.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "core/table.hpp"
#include "sim/random.hpp"

namespace preylab::calibration {

namespace {

// Stream domains of the calibration (apart from the simulator's 1-4).
constexpr std::uint64_t kCandidateDomain = 101;
constexpr std::uint64_t kModelSeedDomain = 102;
constexpr std::uint64_t kHeldOutDomain = 103;

std::uint64_t candidate_key(std::uint64_t seed, int t, int j) {
  return sim::derive_key(
      sim::derive_key(sim::derive_key(seed, kCandidateDomain), static_cast<std::uint64_t>(t)),
      static_cast<std::uint64_t>(j));
}

std::uint64_t model_seed(std::uint64_t seed, int t, int j) {
  return sim::derive_key(
      sim::derive_key(sim::derive_key(seed, kModelSeedDomain), static_cast<std::uint64_t>(t)),
      static_cast<std::uint64_t>(j));
}

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;

Eigen::Map<const Vector> as_vector(const std::vector<double>& theta) {
  return {theta.data(), static_cast<Eigen::Index>(theta.size())};
}

// Σ_k v_k (x_k − c)(x_k − c)ᵀ over points x_k with weights v_k (summing to 1).
Matrix second_moment_about(const std::vector<const Particle*>& points, const std::vector<double>& v,
                           const Vector& c) {
  const auto d = c.size();
  Matrix m = Matrix::Zero(d, d);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vector x = as_vector(points[k]->theta) - c;
    m += v[k] * x * x.transpose();
  }
  return m;
}

Vector weighted_mean(const std::vector<const Particle*>& points, const std::vector<double>& v,
                     Eigen::Index d) {
  Vector mean = Vector::Zero(d);
  for (std::size_t k = 0; k < points.size(); ++k)
    mean += v[k] * as_vector(points[k]->theta);
  return mean;
}

}  // namespace

struct PerturbationKernel::Component {
  Matrix lower;         // Cholesky factor L of Σ
  Matrix inverse;       // Σ⁻¹
  double log_norm = 0;  // log of the normal density's constant: −(d/2) log 2π − Σ log L_ii
};

namespace {

PerturbationKernel::Component make_component(Matrix cov, const Vector& mean) {
  // A collapsed dimension (all particles equal in it) would make Σ singular: keep a tiny floor.
  for (Eigen::Index i = 0; i < cov.rows(); ++i)
    cov(i, i) = std::max(cov(i, i), 1e-12 * (1.0 + mean(i) * mean(i)));
  Eigen::LLT<Matrix> llt(cov);
  if (llt.info() != Eigen::Success) {
    cov = Matrix(cov.diagonal().asDiagonal());
    llt.compute(cov);
  }
  PerturbationKernel::Component c;
  c.lower = llt.matrixL();
  c.inverse = llt.solve(Matrix::Identity(cov.rows(), cov.cols()));
  c.log_norm = -0.5 * static_cast<double>(cov.rows()) * std::log(2.0 * std::numbers::pi) -
               c.lower.diagonal().array().log().sum();
  return c;
}

}  // namespace

std::string kernel_name(KernelKind kind) {
  switch (kind) {
    case KernelKind::global:
      return "global";
    case KernelKind::local:
      return "local";
    case KernelKind::silverman:
      return "silverman";
    case KernelKind::silverman_n:
      return "silverman-n";
  }
  return "global";
}

bool parse_kernel(const std::string& name, KernelKind& kind) {
  for (KernelKind k :
       {KernelKind::global, KernelKind::local, KernelKind::silverman, KernelKind::silverman_n}) {
    if (name == kernel_name(k)) {
      kind = k;
      return true;
    }
  }
  return false;
}

PerturbationKernel::PerturbationKernel(KernelKind kind, const std::vector<Particle>& previous,
                                       double epsilon) {
  if (previous.empty())
    throw std::invalid_argument("ABC-SMC: a kernel needs a previous population");
  const auto d = static_cast<Eigen::Index>(previous.front().theta.size());
  std::vector<const Particle*> all;
  double total = 0.0;
  for (const Particle& p : previous) {
    all.push_back(&p);
    total += p.weight;
    centres_.push_back(p.theta);
    weights_.push_back(p.weight);
  }
  double running = 0.0;
  for (double w : weights_)
    cumulative_.push_back(running += w);
  if (!(std::fabs(total - 1.0) < 1e-9))
    throw std::invalid_argument("ABC-SMC: the previous population's weights must sum to 1");
  const Vector mean = weighted_mean(all, weights_, d);
  const Matrix moment = second_moment_about(all, weights_, mean);  // biased weighted covariance
  // The previous particles already within the new tolerance (Filippi et al.'s θ̃), weights
  // renormalised; all of them when none is (cannot happen with a quantile tolerance).
  std::vector<const Particle*> within;
  std::vector<double> within_w;
  for (std::size_t i = 0; i < previous.size(); ++i) {
    if (previous[i].distance <= epsilon) {
      within.push_back(all[i]);
      within_w.push_back(weights_[i]);
    }
  }
  if (within.empty()) {
    within = all;
    within_w = weights_;
  }
  const double within_total = std::accumulate(within_w.begin(), within_w.end(), 0.0);
  for (double& w : within_w)
    w /= within_total;
  const Vector within_mean = weighted_mean(within, within_w, d);
  const Matrix within_moment = second_moment_about(within, within_w, within_mean);

  auto components = std::make_shared<std::vector<Component>>();
  switch (kind) {
    case KernelKind::global: {
      // Σ_i Σ_k w_i w̃_k (θ̃_k − θ_i)(θ̃_k − θ_i)ᵀ = C + C̃ + (m − m̃)(m − m̃)ᵀ (biased covariances).
      const Vector shift = mean - within_mean;
      components->push_back(
          make_component(moment + within_moment + shift * shift.transpose(), mean));
      break;
    }
    case KernelKind::local:
      // Σ_i = C̃ + (m̃ − θ_i)(m̃ − θ_i)ᵀ.
      for (const Particle* p : all) {
        const Vector shift = within_mean - as_vector(p->theta);
        components->push_back(make_component(within_moment + shift * shift.transpose(), mean));
      }
      break;
    case KernelKind::silverman:
    case KernelKind::silverman_n: {
      double sum_w2 = 0.0;
      for (double w : weights_)
        sum_w2 += w * w;
      // Unbiased weighted covariance (reliability weights), as numpy.cov(aweights=w) in pyABC.
      Matrix cov = moment;
      if (sum_w2 < 1.0)
        cov /= (1.0 - sum_w2);
      const double n =
          kind == KernelKind::silverman ? 1.0 / sum_w2 : static_cast<double>(previous.size());
      const double h = std::pow(4.0 / (n * (static_cast<double>(d) + 2.0)),
                                1.0 / (static_cast<double>(d) + 4.0));
      components->push_back(make_component(cov * (h * h), mean));
      break;
    }
  }
  components_ = std::move(components);
}

std::size_t PerturbationKernel::components() const {
  return centres_.size();
}

std::vector<double> PerturbationKernel::covariance(std::size_t j) const {
  const Component& c = (*components_)[components_->size() == 1 ? 0 : j];
  const Matrix cov = c.lower * c.lower.transpose();
  std::vector<double> out;
  for (Eigen::Index r = 0; r < cov.rows(); ++r)
    for (Eigen::Index k = 0; k < cov.cols(); ++k)
      out.push_back(cov(r, k));
  return out;
}

std::vector<double> PerturbationKernel::propose(const Prior& prior, sim::RandomStream& rng) const {
  const std::size_t d = prior.dimension();
  const std::vector<double>& cumulative = cumulative_;
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const double u = rng.uniform() * cumulative.back();
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    const std::size_t a = std::min<std::size_t>(static_cast<std::size_t>(it - cumulative.begin()),
                                                centres_.size() - 1);
    Vector z(static_cast<Eigen::Index>(d));
    for (std::size_t i = 0; i < d; ++i)
      z(static_cast<Eigen::Index>(i)) = rng.normal();
    const Vector step = (*components_)[components_->size() == 1 ? 0 : a].lower * z;
    std::vector<double> theta(d);
    for (std::size_t i = 0; i < d; ++i)
      theta[i] = centres_[a][i] + step(static_cast<Eigen::Index>(i));
    if (prior.contains(theta))
      return theta;
  }
  throw std::runtime_error("ABC-SMC: the perturbation kernel keeps leaving the prior's support");
}

double PerturbationKernel::log_density(const std::vector<double>& theta) const {
  return log_density_but_shared_constant(theta) +
         (components_->size() == 1 ? components_->front().log_norm : 0.0);
}

double PerturbationKernel::log_density_but_shared_constant(const std::vector<double>& theta) const {
  const Eigen::Map<const Vector> x = as_vector(theta);
  const bool shared = components_->size() == 1;
  std::vector<double> terms;
  terms.reserve(centres_.size());
  for (std::size_t j = 0; j < centres_.size(); ++j) {
    const Component& c = (*components_)[shared ? 0 : j];
    const Vector r = x - as_vector(centres_[j]);
    terms.push_back(std::log(weights_[j]) + (shared ? 0.0 : c.log_norm) -
                    0.5 * r.dot(c.inverse * r));
  }
  const double top = *std::max_element(terms.begin(), terms.end());
  double sum = 0.0;
  for (double v : terms)
    sum += std::exp(v - top);
  return top + std::log(sum);
}

std::vector<double> importance_weights(const PerturbationKernel& kernel,
                                       const std::vector<std::vector<double>>& accepted) {
  // The prior is uniform on its support and every accepted θ lies in it: prior(θ) is one
  // constant, and so is the truncated proposal's normalisation (see propose) and, for a kernel
  // with one Σ, the normal's constant (left out: the weights of the shipped profiles' fits
  // stay bit-identical).
  if (accepted.empty())
    return {};
  std::vector<double> log_w;
  log_w.reserve(accepted.size());
  for (const std::vector<double>& theta : accepted)
    log_w.push_back(-kernel.log_density_but_shared_constant(theta));
  const double top = *std::max_element(log_w.begin(), log_w.end());
  double total = 0.0;
  for (double& v : log_w)
    total += (v = std::exp(v - top));
  for (double& v : log_w)
    v /= total;
  return log_w;
}

bool Prior::in_box(const std::vector<double>& theta) const {
  for (std::size_t i = 0; i < theta.size(); ++i) {
    if (!(theta[i] >= low[i] && theta[i] <= high[i]))
      return false;
  }
  return true;
}

bool Prior::contains(const std::vector<double>& theta) const {
  return in_box(theta) && (!constraint || constraint(theta));
}

double weighted_quantile(std::vector<double> values, std::vector<double> weights, double alpha) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  // Cumulative weight at each point's midpoint, then linear interpolation (pyABC).
  double running = 0.0;
  std::vector<double> points, cumulative;
  for (std::size_t i : order) {
    cumulative.push_back((running + 0.5 * weights[i]) / total);
    running += weights[i];
    points.push_back(values[i]);
  }
  if (alpha <= cumulative.front())
    return points.front();
  if (alpha >= cumulative.back())
    return points.back();
  const auto it = std::lower_bound(cumulative.begin(), cumulative.end(), alpha);
  const std::size_t k = static_cast<std::size_t>(it - cumulative.begin());
  const double f = (alpha - cumulative[k - 1]) / (cumulative[k] - cumulative[k - 1]);
  return points[k - 1] + f * (points[k] - points[k - 1]);
}

double effective_sample_size(const std::vector<double>& weights) {
  double sum = 0.0, sum2 = 0.0;
  for (double w : weights) {
    sum += w;
    sum2 += w * w;
  }
  return sum2 > 0.0 ? sum * sum / sum2 : 0.0;
}

std::uint64_t held_out_seed(std::uint64_t seed, int k) {
  return sim::derive_key(sim::derive_key(seed, kHeldOutDomain), static_cast<std::uint64_t>(k));
}

namespace {

// Candidate j of generation t: from the prior (within its constraint) at t = 0, else proposed
// by the kernel around the previous generation; each from its own seeded stream. A prior whose
// constraint no draw satisfies (the space and the targets' constraint exclude each other) is an
// input error.
core::Expected<Candidate> make_candidate(const Prior& prior,
                                         const std::optional<PerturbationKernel>& kernel,
                                         std::uint64_t seed, int t, int j) {
  Candidate c;
  c.generation = t;
  c.index = j;
  c.model_seed = model_seed(seed, t, j);
  sim::RandomStream rng(candidate_key(seed, t, j));
  if (t == 0) {
    const std::size_t d = prior.dimension();
    c.theta.resize(d);
    for (int attempt = 0;; ++attempt) {
      if (attempt == 100000) {
        return core::input_error({}, "prior-constraint-infeasible",
                                 "ABC-SMC: the prior's constraint holds almost nowhere (no "
                                 "draw of 100000 from the space satisfies it)");
      }
      for (std::size_t i = 0; i < d; ++i)
        c.theta[i] = rng.uniform(prior.low[i], prior.high[i]);
      if (prior.contains(c.theta))
        break;
    }
  } else {
    c.theta = kernel->propose(prior, rng);
  }
  return c;
}

// The batch's candidates within the generation's tolerance, in candidate order, until it holds
// n particles; *needed: candidates up to and including the last one accepted.
void accept_within_epsilon(const std::vector<Candidate>& candidates,
                           const std::vector<Evaluation>& evaluations, int n,
                           Generation& generation, int* needed) {
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    if (static_cast<int>(generation.particles.size()) >= n)
      break;
    if (!(evaluations[k].distance <= generation.epsilon))
      continue;
    Particle p;
    p.theta = candidates[k].theta;
    p.distance = evaluations[k].distance;
    p.candidate = candidates[k].index;
    p.model_seed = candidates[k].model_seed;
    p.summary = evaluations[k].summary;
    generation.particles.push_back(std::move(p));
    *needed = candidates[k].index + 1;
  }
}

// Evaluates batches until the generation holds n particles, the budget runs out (false) or
// acceptance practically vanishes (true); *needed as accept_within_epsilon's. Fails as
// make_candidate does.
core::Expected<bool> fill_generation(const Prior& prior, const AbcOptions& options,
                                     const std::optional<PerturbationKernel>& kernel,
                                     const BatchEvaluator& evaluate, const BatchCallback& on_batch,
                                     int n, int batch, Generation& generation, AbcResult& result,
                                     int* needed) {
  const int t = generation.t;
  if (on_batch)
    on_batch(t, 0, 0);
  for (int first = 0; static_cast<int>(generation.particles.size()) < n; first += batch) {
    if (options.budget > 0 &&
        result.evaluations + static_cast<std::uint64_t>(batch) > options.budget)
      return false;
    std::vector<Candidate> candidates;
    for (int j = first; j < first + batch; ++j) {
      core::Expected<Candidate> candidate = make_candidate(prior, kernel, options.seed, t, j);
      if (!candidate)
        return candidate.take_diagnostics();
      candidates.push_back(std::move(*candidate));
    }
    const std::vector<Evaluation> evaluations = evaluate(candidates);
    if (evaluations.size() != candidates.size())
      throw std::runtime_error("ABC-SMC: the evaluator returned the wrong number of results");
    result.evaluations += candidates.size();
    generation.evaluated += batch;
    accept_within_epsilon(candidates, evaluations, n, generation, needed);
    if (on_batch)
      on_batch(t, generation.evaluated, static_cast<int>(generation.particles.size()));
    if (t > 0 && generation.evaluated >= batch * 1000)
      break;  // practically no acceptance: stop below
  }
  return true;
}

// Importance weights (generation 0 is the prior itself: equal weights), ESS and acceptance rate
// (n accepted of `needed` candidates).
void weigh_generation(const std::optional<PerturbationKernel>& kernel, int n, int needed,
                      Generation& generation) {
  std::vector<double> weights(generation.particles.size(),
                              1.0 / static_cast<double>(generation.particles.size()));
  if (generation.t > 0) {
    std::vector<std::vector<double>> accepted;
    for (const Particle& p : generation.particles)
      accepted.push_back(p.theta);
    weights = importance_weights(*kernel, accepted);
  }
  for (std::size_t i = 0; i < generation.particles.size(); ++i)
    generation.particles[i].weight = weights[i];
  generation.ess = effective_sample_size(weights);
  generation.acceptance = static_cast<double>(n) / static_cast<double>(needed);
}

}  // namespace

core::Expected<AbcResult> run_abc_smc(const Prior& prior, const AbcOptions& options,
                                      const BatchEvaluator& evaluate,
                                      const GenerationCallback& on_generation,
                                      const BatchCallback& on_batch) {
  if (prior.dimension() == 0)
    throw std::invalid_argument("ABC-SMC: no parameters to fit");
  if (options.population < 2)
    throw std::invalid_argument("ABC-SMC: the population needs at least 2 particles");
  const int n = options.population;
  const int batch = options.batch > 0 ? options.batch : n;
  AbcResult result;

  for (int t = 0; t < options.max_generations; ++t) {
    const auto start = std::chrono::steady_clock::now();
    Generation generation;
    generation.t = t;
    std::optional<PerturbationKernel> kernel;
    if (t > 0) {
      // The tolerance: the alpha quantile of the previous generation's weighted distances.
      const std::vector<Particle>& previous = result.generations.back().particles;
      std::vector<double> distances, weights;
      for (const Particle& p : previous) {
        distances.push_back(p.distance);
        weights.push_back(p.weight);
      }
      generation.epsilon = weighted_quantile(distances, weights, options.alpha);
      kernel.emplace(options.kernel, previous, generation.epsilon);
    }
    int needed = 0;  // candidates up to and including the N-th accepted
    const core::Expected<bool> filled = fill_generation(prior, options, kernel, evaluate, on_batch,
                                                        n, batch, generation, result, &needed);
    if (!filled)
      return filled.errors();
    if (!*filled) {
      result.stop_reason = "budget of " +
                           core::count_of(static_cast<std::size_t>(options.budget), "evaluation") +
                           " reached";
      break;
    }
    if (static_cast<int>(generation.particles.size()) < n) {
      result.stop_reason = "acceptance collapsed";
      break;
    }
    weigh_generation(kernel, n, needed, generation);
    generation.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.generations.push_back(std::move(generation));
    if (on_generation)
      on_generation(result.generations.back());
    const Generation& last = result.generations.back();
    if (t > 0 && last.epsilon <= options.min_epsilon) {
      result.stop_reason = "epsilon reached the minimum";
      break;
    }
    if (t > 0 && last.acceptance < options.min_acceptance) {
      result.stop_reason = "acceptance rate below the minimum";
      break;
    }
  }
  if (result.stop_reason.empty())
    result.stop_reason = "maximum number of generations";
  return result;
}

}  // namespace preylab::calibration
