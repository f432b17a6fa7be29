#include "analysis/kernels.hpp"

#include "stats/agreement.hpp"

#include <algorithm>
#include <bit>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace preylab::analysis::kernels {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Midranks (1-based) of values; ties share the mean of their ranks.
std::vector<double> midranks(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]])
      ++j;
    const double rank = (static_cast<double>(i) + static_cast<double>(j)) / 2.0 + 1.0;
    for (std::size_t m = i; m <= j; ++m)
      ranks[order[m]] = rank;
    i = j + 1;
  }
  return ranks;
}

double scale_tolerance(const std::vector<double>& d) {
  double total = 0.0;
  for (double v : d)
    total += std::abs(v);
  return 1e-9 * std::max(total, 1e-300);
}
}  // namespace

std::size_t Random::index(std::size_t n) {
  if (n == 0)
    throw std::invalid_argument("Random::index(0)");
  const std::uint64_t r = bits() >> 32;
  return static_cast<std::size_t>((r * static_cast<std::uint64_t>(n)) >> 32);
}

std::uint64_t derive_seed(std::uint64_t seed, const std::string& label) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : label) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return splitmix64(seed ^ splitmix64(hash));
}

FriedmanResult friedman(const std::vector<std::vector<double>>& blocks) {
  FriedmanResult result;
  std::vector<const std::vector<double>*> complete;
  std::size_t k = 0;
  for (const auto& row : blocks) {
    if (row.empty())
      continue;
    if (k == 0)
      k = row.size();
    if (row.size() != k)
      throw std::invalid_argument("friedman: rows of different length");
    if (std::all_of(row.begin(), row.end(), [](double v) { return std::isfinite(v); })) {
      complete.push_back(&row);
    }
  }
  result.n_blocks = static_cast<int>(complete.size());
  result.df = k > 0 ? static_cast<int>(k) - 1 : 0;
  if (k < 2 || complete.size() < 2) {
    result.statistic = kNaN;
    result.p_value = kNaN;
    return result;
  }
  std::vector<double> rank_sums(k, 0.0);
  double tie_term = 0.0;  // Σ over blocks and tie groups of t^3 - t
  for (const auto* row : complete) {
    const std::vector<double> ranks = midranks(*row);
    for (std::size_t j = 0; j < k; ++j)
      rank_sums[j] += ranks[j];
    std::vector<double> sorted = *row;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < k;) {
      std::size_t j = i;
      while (j + 1 < k && sorted[j + 1] == sorted[i])
        ++j;
      const double t = static_cast<double>(j - i + 1);
      tie_term += t * t * t - t;
      i = j + 1;
    }
  }
  const double n = static_cast<double>(complete.size());
  const double kk = static_cast<double>(k);
  double numerator = 0.0;
  for (double r : rank_sums)
    numerator += (r - n * (kk + 1.0) / 2.0) * (r - n * (kk + 1.0) / 2.0);
  const double denominator = n * kk * (kk + 1.0) - tie_term / (kk - 1.0);
  if (denominator <= 0.0) {  // every block fully tied
    result.statistic = kNaN;
    result.p_value = kNaN;
    return result;
  }
  result.statistic = 12.0 * numerator / denominator;
  boost::math::chi_squared chi2(kk - 1.0);
  result.p_value = boost::math::cdf(boost::math::complement(chi2, std::max(result.statistic, 0.0)));
  return result;
}

double friedman_exact_floor(int k, int b) {
  if (k < 2 || b < 1)
    return 1.0;
  double log_k_factorial = 0.0;
  for (int i = 2; i <= k; ++i)
    log_k_factorial += std::log(static_cast<double>(i));
  return std::exp(-log_k_factorial * static_cast<double>(b - 1));
}

SignFlipResult sign_flip_test(const std::vector<double>& d, Tail tail, int exact_max, int resamples,
                              Random& random) {
  SignFlipResult result;
  result.n = static_cast<int>(d.size());
  const double observed = std::accumulate(d.begin(), d.end(), 0.0);
  result.statistic = observed;
  if (d.empty())
    return result;
  const double tol = scale_tolerance(d);
  // "At least as extreme" in the chosen tail, with a tolerance for rounding of equal sums.
  auto extreme = [&](double s) {
    return tail == Tail::greater ? s >= observed - tol : s <= observed + tol;
  };
  int nonzero = 0;
  for (double v : d)
    nonzero += std::abs(v) > tol ? 1 : 0;
  if (result.n <= exact_max) {
    // Gray-code walk over all 2^n sign patterns: one sign changes per step.
    const std::uint64_t patterns = std::uint64_t{1} << result.n;
    std::vector<int> sign(d.size(), 1);
    double sum = observed;
    std::uint64_t count = extreme(sum) ? 1 : 0;
    for (std::uint64_t step = 1; step < patterns; ++step) {
      const int bit = std::countr_zero(step);
      sum -= 2.0 * sign[static_cast<std::size_t>(bit)] * d[static_cast<std::size_t>(bit)];
      sign[static_cast<std::size_t>(bit)] = -sign[static_cast<std::size_t>(bit)];
      count += extreme(sum) ? 1 : 0;
    }
    result.exact = true;
    result.p_value = static_cast<double>(count) / static_cast<double>(patterns);
    result.floor_p = std::ldexp(1.0, -nonzero);
    return result;
  }
  result.exact = false;
  std::uint64_t count = 0;
  const std::size_t n = d.size();
  for (int r = 0; r < resamples; ++r) {
    double flipped = 0.0;  // Σ of the d_i whose sign is flipped in this draw
    for (std::size_t base = 0; base < n; base += 64) {
      std::uint64_t word = random.bits();
      const std::size_t end = std::min(n, base + 64);
      for (std::size_t i = base; i < end; ++i, word >>= 1) {
        flipped += static_cast<double>(word & 1U) * d[i];
      }
    }
    count += extreme(observed - 2.0 * flipped) ? 1 : 0;
  }
  result.p_value = (1.0 + static_cast<double>(count)) / (1.0 + static_cast<double>(resamples));
  result.floor_p =
      std::max(std::ldexp(1.0, -nonzero), 1.0 / (1.0 + static_cast<double>(resamples)));
  return result;
}

std::vector<double> holm(const std::vector<double>& p) {
  const std::size_t m = p.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(m);
  double running = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const double value = std::min(1.0, static_cast<double>(m - i) * p[order[i]]);
    running = std::max(running, value);
    adjusted[order[i]] = running;
  }
  return adjusted;
}

double rank_biserial(const std::vector<double>& d) {
  std::vector<double> magnitudes;
  std::vector<int> signs;
  const double tol = scale_tolerance(d);
  for (double v : d) {
    if (std::abs(v) <= tol)
      continue;  // zero differences carry no sign (Wilcoxon's convention)
    magnitudes.push_back(std::abs(v));
    signs.push_back(v > 0 ? 1 : -1);
  }
  if (magnitudes.empty())
    return 0.0;
  const std::vector<double> ranks = midranks(magnitudes);
  double plus = 0.0;
  double minus = 0.0;
  for (std::size_t i = 0; i < ranks.size(); ++i)
    (signs[i] > 0 ? plus : minus) += ranks[i];
  return (plus - minus) / (plus + minus);
}

double cliffs_delta(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.empty() || y.empty())
    return kNaN;
  long long balance = 0;
  for (double a : x) {
    for (double b : y)
      balance += (a > b) - (a < b);
  }
  return static_cast<double>(balance) /
         (static_cast<double>(x.size()) * static_cast<double>(y.size()));
}

double kendall_tau_b(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  double concordant_minus_discordant = 0.0;
  double pairs_x = 0.0;  // pairs not tied in x
  double pairs_y = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const int sx = (x[i] > x[j]) - (x[i] < x[j]);
      const int sy = (y[i] > y[j]) - (y[i] < y[j]);
      concordant_minus_discordant += sx * sy;
      pairs_x += sx != 0 ? 1.0 : 0.0;
      pairs_y += sy != 0 ? 1.0 : 0.0;
    }
  }
  if (pairs_x == 0.0 || pairs_y == 0.0)
    return kNaN;
  return concordant_minus_discordant / std::sqrt(pairs_x * pairs_y);
}

namespace {
double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  if (x.size() < 2)
    return kNaN;
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx == 0.0 || syy == 0.0)
    return kNaN;
  return sxy / std::sqrt(sxx * syy);
}
}  // namespace

RankAgreement rank_agreement(const std::vector<double>& x, const std::vector<double>& y,
                             int resamples, Random& random) {
  if (x.size() != y.size())
    throw std::invalid_argument("rank_agreement: sizes differ");
  RankAgreement result;
  result.tau_b = kendall_tau_b(x, y);
  result.pearson = pearson(x, y);
  if (std::isnan(result.tau_b)) {
    result.p_greater = kNaN;
    result.p_two_sided = kNaN;
    return result;
  }
  constexpr double kTol = 1e-12;
  std::vector<double> permuted = y;
  std::uint64_t greater = 0;
  std::uint64_t two_sided = 0;
  std::uint64_t total = 0;
  auto tally = [&] {
    const double tau = kendall_tau_b(x, permuted);
    greater += tau >= result.tau_b - kTol ? 1 : 0;
    two_sided += std::abs(tau) >= std::abs(result.tau_b) - kTol ? 1 : 0;
    ++total;
  };
  if (x.size() <= 8) {
    std::vector<std::size_t> order(y.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    do {
      for (std::size_t i = 0; i < order.size(); ++i)
        permuted[i] = y[order[i]];
      tally();
    } while (std::next_permutation(order.begin(), order.end()));
    result.exact = true;
    result.p_greater = static_cast<double>(greater) / static_cast<double>(total);
    result.p_two_sided = static_cast<double>(two_sided) / static_cast<double>(total);
    return result;
  }
  result.exact = false;
  for (int r = 0; r < resamples; ++r) {
    for (std::size_t i = permuted.size() - 1; i > 0; --i)
      std::swap(permuted[i], permuted[random.index(i + 1)]);
    tally();
  }
  result.p_greater = (1.0 + static_cast<double>(greater)) / (1.0 + static_cast<double>(total));
  result.p_two_sided = (1.0 + static_cast<double>(two_sided)) / (1.0 + static_cast<double>(total));
  return result;
}

// The distances are stats/'s (one implementation); this overload only adapts std::vector.
double wasserstein1(std::vector<double> x, std::vector<double> y) {
  if (x.empty() || y.empty())
    return kNaN;
  return stats::wasserstein1_distance(
      Eigen::Map<const Eigen::VectorXd>(x.data(), Eigen::Index(x.size())),
      Eigen::Map<const Eigen::VectorXd>(y.data(), Eigen::Index(y.size())));
}

double ks_distance(std::vector<double> x, std::vector<double> y) {
  if (x.empty() || y.empty())
    return kNaN;
  return stats::ks_distance(Eigen::Map<const Eigen::VectorXd>(x.data(), Eigen::Index(x.size())),
                            Eigen::Map<const Eigen::VectorXd>(y.data(), Eigen::Index(y.size())));
}

double quantile(std::vector<double> values, double q) {
  if (values.empty())
    return kNaN;
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1.0) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace preylab::analysis::kernels
