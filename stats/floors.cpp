#include "stats/floors.hpp"

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <cmath>

namespace preylab::stats {

double permutation_floor_p(int n_pairs, Alternative alternative) {
  if (n_pairs <= 0)
    return 1.0;
  const double one_sided = std::ldexp(1.0, -n_pairs);
  return alternative == Alternative::two_sided ? std::min(1.0, 2.0 * one_sided) : one_sided;
}

double friedman_floor_p(int n_blocks, int k, FriedmanMethod method) {
  if (n_blocks < 2 || k < 2)
    return 1.0;
  if (method == FriedmanMethod::exact) {
    // Every block ranking alike is the most extreme outcome; k! of the (k!)^n arrangements
    // achieve it: (k!)^(1 - n).
    const double log_factorial = std::lgamma(static_cast<double>(k) + 1.0);
    return std::exp(-log_factorial * static_cast<double>(n_blocks - 1));
  }
  const double max_statistic = static_cast<double>(n_blocks) * static_cast<double>(k - 1);
  const boost::math::chi_squared_distribution<double> dist(static_cast<double>(k - 1));
  return boost::math::cdf(boost::math::complement(dist, max_statistic));
}

double adjusted_floor_p(double raw_floor, int m_comparisons, AdjustMethod method) {
  const double m = std::max(1, m_comparisons);
  switch (method) {
    case AdjustMethod::holm:
    case AdjustMethod::bonferroni:
      return std::min(1.0, m * raw_floor);
    case AdjustMethod::hochberg:
      return raw_floor;
    case AdjustMethod::holm_sidak:
      return -std::expm1(m * std::log1p(-raw_floor));
  }
  return std::min(1.0, m * raw_floor);
}

int min_pairs_for_alpha(double alpha, int m_comparisons, Alternative alternative,
                        AdjustMethod method) {
  for (int n = 1; n <= 64; ++n) {
    if (adjusted_floor_p(permutation_floor_p(n, alternative), m_comparisons, method) <= alpha) {
      return n;
    }
  }
  return -1;
}

int min_blocks_for_alpha(double alpha, int k, FriedmanMethod method) {
  for (int n = 2; n <= 1'000'000; ++n) {
    if (friedman_floor_p(n, k, method) <= alpha)
      return n;
  }
  return -1;
}

DesignFloor design_floor(int n_pairs, int k, double alpha, Alternative alternative,
                         AdjustMethod adjust) {
  DesignFloor floor;
  floor.n_pairs = n_pairs;
  floor.k = k;
  floor.m_comparisons = k * (k - 1) / 2;
  floor.alpha = alpha;
  floor.friedman_floor = friedman_floor_p(n_pairs, k, FriedmanMethod::chi_square);
  floor.friedman_exact_floor = friedman_floor_p(n_pairs, k, FriedmanMethod::exact);
  floor.permutation_floor = permutation_floor_p(n_pairs, alternative);
  floor.permutation_adjusted_floor =
      adjusted_floor_p(floor.permutation_floor, floor.m_comparisons, adjust);
  floor.friedman_can_reach_alpha = floor.friedman_floor <= alpha;
  floor.pairwise_can_reach_alpha = floor.permutation_adjusted_floor <= alpha;
  floor.min_pairs_pairwise = min_pairs_for_alpha(alpha, floor.m_comparisons, alternative, adjust);
  floor.min_blocks_friedman = min_blocks_for_alpha(alpha, k, FriedmanMethod::chi_square);
  return floor;
}

}  // namespace preylab::stats
