#include "calibration/abc_smc.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>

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

// The perturbation kernel of one generation: N(θ_ancestor, Σ), Σ = h² · weighted covariance.
struct Kernel {
  Eigen::MatrixXd lower;    // Cholesky factor L of Σ
  Eigen::MatrixXd inverse;  // Σ⁻¹
};

Kernel make_kernel(const std::vector<Particle>& particles, std::size_t d) {
  const auto n = static_cast<double>(particles.size());
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(d));
  for (const Particle& p : particles)
    mean +=
        p.weight * Eigen::Map<const Eigen::VectorXd>(p.theta.data(), static_cast<Eigen::Index>(d));
  Eigen::MatrixXd cov =
      Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(d));
  double sum_w2 = 0.0;
  for (const Particle& p : particles) {
    const Eigen::VectorXd x =
        Eigen::Map<const Eigen::VectorXd>(p.theta.data(), static_cast<Eigen::Index>(d)) - mean;
    cov += p.weight * x * x.transpose();
    sum_w2 += p.weight * p.weight;
  }
  // Unbiased weighted covariance (reliability weights), as numpy.cov(aweights=w) in pyABC.
  if (sum_w2 < 1.0)
    cov /= (1.0 - sum_w2);
  const double h =
      std::pow(4.0 / (n * (static_cast<double>(d) + 2.0)), 1.0 / (static_cast<double>(d) + 4.0));
  cov *= h * h;
  // A collapsed dimension (all particles equal) would make Σ singular: keep a tiny floor.
  for (Eigen::Index i = 0; i < cov.rows(); ++i)
    cov(i, i) = std::max(cov(i, i), 1e-12 * (1.0 + mean(i) * mean(i)));
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  if (llt.info() != Eigen::Success) {
    cov = cov.diagonal().asDiagonal();
    llt.compute(cov);
  }
  Kernel kernel;
  kernel.lower = llt.matrixL();
  kernel.inverse = llt.solve(Eigen::MatrixXd::Identity(cov.rows(), cov.cols()));
  return kernel;
}

// Draws candidate j of generation t (t >= 1) from the previous population.
std::vector<double> propose(const Prior& prior, const std::vector<Particle>& previous,
                            const std::vector<double>& cumulative, const Kernel& kernel,
                            sim::RandomStream& rng) {
  const std::size_t d = prior.dimension();
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const double u = rng.uniform() * cumulative.back();
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), u);
    const std::size_t a = std::min<std::size_t>(static_cast<std::size_t>(it - cumulative.begin()),
                                                previous.size() - 1);
    Eigen::VectorXd z(static_cast<Eigen::Index>(d));
    for (std::size_t i = 0; i < d; ++i)
      z(static_cast<Eigen::Index>(i)) = rng.normal();
    const Eigen::VectorXd step = kernel.lower * z;
    std::vector<double> theta(d);
    for (std::size_t i = 0; i < d; ++i)
      theta[i] = previous[a].theta[i] + step(static_cast<Eigen::Index>(i));
    if (prior.contains(theta))
      return theta;
  }
  throw std::runtime_error("ABC-SMC: the perturbation kernel keeps leaving the prior's support");
}

// log Σ_j w_j K(θ | θ_j) up to a constant shared by every θ of the generation.
double log_proposal_density(const std::vector<double>& theta, const std::vector<Particle>& previous,
                            const Kernel& kernel) {
  const auto d = static_cast<Eigen::Index>(theta.size());
  const Eigen::Map<const Eigen::VectorXd> x(theta.data(), d);
  std::vector<double> terms;
  terms.reserve(previous.size());
  for (const Particle& p : previous) {
    const Eigen::VectorXd r = x - Eigen::Map<const Eigen::VectorXd>(p.theta.data(), d);
    terms.push_back(std::log(p.weight) - 0.5 * r.dot(kernel.inverse * r));
  }
  const double top = *std::max_element(terms.begin(), terms.end());
  double sum = 0.0;
  for (double v : terms)
    sum += std::exp(v - top);
  return top + std::log(sum);
}

}  // namespace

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

AbcResult run_abc_smc(const Prior& prior, const AbcOptions& options, const BatchEvaluator& evaluate,
                      const GenerationCallback& on_generation) {
  if (prior.dimension() == 0)
    throw std::invalid_argument("ABC-SMC: no parameters to fit");
  if (options.population < 2)
    throw std::invalid_argument("ABC-SMC: the population needs at least 2 particles");
  const int n = options.population;
  const int batch = options.batch > 0 ? options.batch : n;
  const std::size_t d = prior.dimension();
  AbcResult result;

  for (int t = 0; t < options.max_generations; ++t) {
    const auto start = std::chrono::steady_clock::now();
    Generation generation;
    generation.t = t;
    const std::vector<Particle>* previous = nullptr;
    Kernel kernel;
    std::vector<double> cumulative;
    if (t > 0) {
      previous = &result.generations.back().particles;
      std::vector<double> distances, weights;
      for (const Particle& p : *previous) {
        distances.push_back(p.distance);
        weights.push_back(p.weight);
      }
      generation.epsilon = weighted_quantile(distances, weights, options.alpha);
      kernel = make_kernel(*previous, d);
      double running = 0.0;
      for (const Particle& p : *previous)
        cumulative.push_back(running += p.weight);
    }
    // Evaluate batches until N are accepted or the budget runs out.
    bool out_of_budget = false;
    int needed = 0;  // candidates up to and including the N-th accepted
    for (int first = 0; static_cast<int>(generation.particles.size()) < n; first += batch) {
      if (options.budget > 0 &&
          result.evaluations + static_cast<std::uint64_t>(batch) > options.budget) {
        out_of_budget = true;
        break;
      }
      std::vector<Candidate> candidates;
      for (int j = first; j < first + batch; ++j) {
        Candidate c;
        c.generation = t;
        c.index = j;
        c.model_seed = model_seed(options.seed, t, j);
        sim::RandomStream rng(candidate_key(options.seed, t, j));
        if (t == 0) {
          c.theta.resize(d);
          for (int attempt = 0;; ++attempt) {
            if (attempt == 100000)
              throw std::runtime_error("ABC-SMC: the prior's constraint holds almost nowhere");
            for (std::size_t i = 0; i < d; ++i)
              c.theta[i] = rng.uniform(prior.low[i], prior.high[i]);
            if (prior.contains(c.theta))
              break;
          }
        } else {
          c.theta = propose(prior, *previous, cumulative, kernel, rng);
        }
        candidates.push_back(std::move(c));
      }
      const std::vector<Evaluation> evaluations = evaluate(candidates);
      if (evaluations.size() != candidates.size())
        throw std::runtime_error("ABC-SMC: the evaluator returned the wrong number of results");
      result.evaluations += candidates.size();
      generation.evaluated += batch;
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
        needed = candidates[k].index + 1;
      }
      if (t > 0 && generation.evaluated >= batch * 1000)
        break;  // practically no acceptance: stop below
    }
    if (out_of_budget) {
      result.stop_reason = "budget of " + std::to_string(options.budget) + " evaluations reached";
      break;
    }
    if (static_cast<int>(generation.particles.size()) < n) {
      result.stop_reason = "acceptance collapsed";
      break;
    }
    // Importance weights; the uniform prior's density is the same everywhere in its support.
    std::vector<double> log_w(generation.particles.size(), 0.0);
    if (t > 0) {
      for (std::size_t i = 0; i < generation.particles.size(); ++i)
        log_w[i] = -log_proposal_density(generation.particles[i].theta, *previous, kernel);
    }
    const double top = *std::max_element(log_w.begin(), log_w.end());
    double total = 0.0;
    for (double& v : log_w)
      total += (v = std::exp(v - top));
    std::vector<double> weights;
    for (std::size_t i = 0; i < generation.particles.size(); ++i) {
      generation.particles[i].weight = log_w[i] / total;
      weights.push_back(generation.particles[i].weight);
    }
    generation.ess = effective_sample_size(weights);
    generation.acceptance = static_cast<double>(n) / static_cast<double>(needed);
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
