// The perturbation kernels' ESS and accuracy on a problem with a known ABC posterior, in the
// calibration's dimension and population (docs/benchmarks.md, Calibration).
//
// Prior U[0, 1]^d, distance |θ − c| (Euclidean, c = the centre): the ABC posterior at tolerance
// ε is uniform on the ball of radius ε around c cut by the box, whose E|θ − c|² this program
// computes by Monte Carlo (uniform points in the ball, those outside the box dropped; for
// ε ≤ 0.5 it is ε² d / (d + 2)). Every kernel runs ABC-SMC (calibration/abc_smc) on the same
// seeds; per generation the table gives the mean ESS / N, acceptance, ε, the relative error of
// the weighted E|θ − c|², and the evaluations made so far.
//
// Usage: preylab_bench_kernel_ess [--dims 9] [--population 48] [--generations 5] [--reps 20]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "calibration/abc_smc.hpp"
#include "sim/random.hpp"

using namespace preylab::calibration;

namespace {

// E|θ − c|² under the uniform law on {|θ − c| ≤ ε} ∩ [0, 1]^d, c = (0.5, ...), by Monte Carlo.
double ball_in_box_r2(double epsilon, int dims) {
  preylab::sim::RandomStream rng(77);
  double sum = 0.0;
  int kept = 0;
  for (int i = 0; i < 200000; ++i) {
    std::vector<double> z(static_cast<std::size_t>(dims));
    double norm = 0.0;
    for (double& v : z) {
      v = rng.normal();
      norm += v * v;
    }
    const double radius = epsilon * std::pow(rng.uniform(), 1.0 / dims) / std::sqrt(norm);
    bool inside = true;
    for (double v : z)
      inside = inside && std::fabs(v * radius) <= 0.5;
    if (!inside)
      continue;
    sum += radius * radius * norm;
    ++kept;
  }
  return kept > 0 ? sum / kept : std::nan("");
}

}  // namespace

int main(int argc, char** argv) {
  int dims = 9, population = 48, generations = 5, reps = 20;
  for (int i = 1; i + 1 < argc; i += 2) {
    const int value = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--dims") == 0)
      dims = value;
    else if (std::strcmp(argv[i], "--population") == 0)
      population = value;
    else if (std::strcmp(argv[i], "--generations") == 0)
      generations = value;
    else if (std::strcmp(argv[i], "--reps") == 0)
      reps = value;
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 1;
    }
  }
  Prior prior;
  for (int k = 0; k < dims; ++k) {
    prior.names.push_back("x" + std::to_string(k));
    prior.low.push_back(0.0);
    prior.high.push_back(1.0);
  }
  const BatchEvaluator distance = [](const std::vector<Candidate>& candidates) {
    std::vector<Evaluation> out;
    for (const Candidate& c : candidates) {
      double r2 = 0.0;
      for (double x : c.theta)
        r2 += (x - 0.5) * (x - 0.5);
      out.push_back(Evaluation{std::sqrt(r2), {}});
    }
    return out;
  };
  std::printf(
      "d = %d, N = %d, %d seeds; per generation: mean ESS/N, acceptance, epsilon, "
      "|relative error| of E|theta - c|^2, evaluations\n",
      dims, population, reps);
  std::printf("kernel       gen  ESS/N  accept  epsilon  r2_error  evaluations so far\n");
  for (KernelKind kind :
       {KernelKind::silverman_n, KernelKind::silverman, KernelKind::global, KernelKind::local}) {
    std::vector<double> ess(generations, 0.0), acceptance(generations, 0.0),
        epsilon(generations, 0.0), error(generations, 0.0), evaluated(generations, 0.0);
    for (int r = 0; r < reps; ++r) {
      AbcOptions options;
      options.population = population;
      options.max_generations = generations;
      options.min_acceptance = 0.0;
      options.seed = static_cast<std::uint64_t>(1000 + r);
      options.kernel = kind;
      const AbcResult result = run_abc_smc(prior, options, distance).value();
      for (std::size_t t = 0; t < result.generations.size(); ++t) {
        const Generation& g = result.generations[t];
        ess[t] += g.ess / population / reps;
        acceptance[t] += g.acceptance / reps;
        evaluated[t] += static_cast<double>(g.evaluated) / reps;
        if (t == 0)
          continue;
        epsilon[t] += g.epsilon / reps;
        double r2 = 0.0;
        for (const Particle& p : g.particles)
          for (double x : p.theta)
            r2 += p.weight * (x - 0.5) * (x - 0.5);
        const double expected = ball_in_box_r2(g.epsilon, dims);
        error[t] += std::fabs(r2 / expected - 1.0) / reps;
      }
    }
    for (int t = 1; t < generations; ++t)
      evaluated[t] += evaluated[t - 1];  // cumulative
    for (int t = 0; t < generations; ++t)
      std::printf("%-12s %3d  %5.3f  %6.3f  %7.4f  %8.3f  %11.1f\n", kernel_name(kind).c_str(), t,
                  ess[t], acceptance[t], t == 0 ? INFINITY : epsilon[t], t == 0 ? 0.0 : error[t],
                  evaluated[t]);
  }
  return 0;
}
