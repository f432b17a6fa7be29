#include "stats/effect_size.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "stats/friedman.hpp"
#include "stats/permutation.hpp"
#include "stats/rng.hpp"

namespace preylab::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> finite_values(const Sample& sample) {
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(sample.size()));
  for (Eigen::Index i = 0; i < sample.size(); ++i) {
    if (!std::isnan(sample(i)))
      values.push_back(sample(i));
  }
  return values;
}

double median_of(std::vector<double> values) {
  if (values.empty())
    return kNaN;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1)
    return upper;
  const double lower =
      *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return (lower + upper) / 2.0;
}

}  // namespace

double rank_biserial_paired(std::span<const double> differences, RankWorkspace& workspace) {
  workspace.magnitudes.clear();
  workspace.signs.clear();
  for (double d : differences) {
    if (std::isnan(d) || d == 0.0)
      continue;
    workspace.magnitudes.push_back(std::abs(d));
    workspace.signs.push_back(d > 0.0 ? 1 : -1);
  }
  const std::size_t n = workspace.magnitudes.size();
  if (n == 0)
    return kNaN;
  workspace.ranks.resize(n);
  workspace.order.resize(n);
  midranks_into(workspace.magnitudes, workspace.ranks, workspace.order);
  double positive = 0.0;
  double negative = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    (workspace.signs[i] > 0 ? positive : negative) += workspace.ranks[i];
  return (positive - negative) / (positive + negative);
}

double rank_biserial_paired(const Sample& differences) {
  RankWorkspace workspace;
  return rank_biserial_paired(
      std::span<const double>(differences.data(), static_cast<std::size_t>(differences.size())),
      workspace);
}

RankBiserialResampler::RankBiserialResampler(std::span<const double> magnitudes)
    : group_of_(magnitudes.size(), -1) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < magnitudes.size(); ++i) {
    if (!std::isnan(magnitudes[i]) && magnitudes[i] != 0.0)
      order.push_back(i);
  }
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return magnitudes[a] < magnitudes[b]; });
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k > 0 && magnitudes[order[k]] != magnitudes[order[k - 1]])
      ++groups_;
    group_of_[order[k]] = static_cast<int>(groups_);
  }
  groups_ += order.empty() ? 0 : 1;
}

double RankBiserialResampler::operator()(std::span<const std::uint32_t> positive,
                                         std::span<const std::uint32_t> negative) const {
  // The same midranks as midranks_into on the resample's nonzero magnitudes.
  std::size_t start = 0;
  double plus = 0.0;
  double minus = 0.0;
  for (std::size_t g = 0; g < groups_; ++g) {
    const std::size_t size = positive[g] + negative[g];
    if (size == 0)
      continue;
    const double rank = (static_cast<double>(start + 1) + static_cast<double>(start + size)) / 2.0;
    plus += static_cast<double>(positive[g]) * rank;
    minus += static_cast<double>(negative[g]) * rank;
    start += size;
  }
  if (start == 0)
    return kNaN;
  return (plus - minus) / (plus + minus);
}

DominanceResult cliffs_delta(const Sample& x, const Sample& y) {
  DominanceResult result;
  const auto xs = finite_values(x);
  auto ys = finite_values(y);
  if (xs.empty() || ys.empty()) {
    result.cliffs_delta = result.a12 = kNaN;
    return result;
  }
  std::sort(ys.begin(), ys.end());
  for (double value : xs) {
    const auto below = std::lower_bound(ys.begin(), ys.end(), value) - ys.begin();
    const auto at_or_below = std::upper_bound(ys.begin(), ys.end(), value) - ys.begin();
    result.greater += below;
    result.ties += at_or_below - below;
    result.less += static_cast<std::int64_t>(ys.size()) - at_or_below;
  }
  const auto pairs = static_cast<double>(xs.size()) * static_cast<double>(ys.size());
  result.cliffs_delta = static_cast<double>(result.greater - result.less) / pairs;
  result.a12 =
      (static_cast<double>(result.greater) + 0.5 * static_cast<double>(result.ties)) / pairs;
  return result;
}

MedianDifferenceResult median_difference(const Sample& differences,
                                         const MedianDifferenceOptions& options) {
  MedianDifferenceResult result;
  result.confidence = options.confidence;
  const auto values = finite_values(differences);
  result.n_pairs = static_cast<int>(values.size());
  if (values.empty()) {
    result.status = Status::invalid_input;
    result.message = "no differences";
    result.median = result.ci_low = result.ci_high = kNaN;
    return result;
  }
  result.median = median_of(values);
  const double alpha = 1.0 - options.confidence;
  const auto [min_it, max_it] = std::minmax_element(values.begin(), values.end());
  const double span = std::max(*max_it - *min_it, std::abs(*max_it) + 1.0);

  if (result.n_pairs <= options.max_exact_pairs) {
    result.method = "sign-flip-inversion";
    const double floor = std::ldexp(1.0, -result.n_pairs);
    if (floor > alpha / 2.0) {
      // No shift can be rejected: the design cannot bound the center.
      result.ci_low = -std::numeric_limits<double>::infinity();
      result.ci_high = std::numeric_limits<double>::infinity();
      result.message = "1/2^N exceeds (1 - confidence)/2: the interval is unbounded";
      return result;
    }
    Sample sample(static_cast<Eigen::Index>(values.size()));
    for (std::size_t i = 0; i < values.size(); ++i)
      sample(static_cast<Eigen::Index>(i)) = values[i];
    PermutationOptions test;
    test.method = PermutationMethod::exact;
    auto p_of = [&](double shift, Alternative alternative) {
      test.alternative = alternative;
      return sign_flip_test(sample, shift, test).p_value;
    };
    // Lower bound: the smallest shift whose upper-tail p exceeds alpha/2. p_greater(d - shift)
    // rises with shift, so bisect between a rejected and an accepted shift.
    auto bisect = [&](double rejected, double accepted, Alternative alternative) {
      for (int step = 0; step < 200; ++step) {
        const double mid = (rejected + accepted) / 2.0;
        if (mid == rejected || mid == accepted)
          break;
        (p_of(mid, alternative) > alpha / 2.0 ? accepted : rejected) = mid;
      }
      return accepted;
    };
    result.ci_low = bisect(*min_it - span, *max_it + span, Alternative::greater);
    result.ci_high = bisect(*max_it + span, *min_it - span, Alternative::less);
    return result;
  }

  result.method = "bootstrap-percentile";
  Xoshiro256 rng(options.seed);
  std::vector<double> medians;
  medians.reserve(options.bootstrap_resamples);
  std::vector<double> resample(values.size());
  for (std::uint64_t r = 0; r < options.bootstrap_resamples; ++r) {
    for (auto& value : resample)
      value = values[rng.below(values.size())];
    medians.push_back(median_of(resample));
  }
  std::sort(medians.begin(), medians.end());
  result.ci_low = quantile_sorted(medians, alpha / 2.0);
  result.ci_high = quantile_sorted(medians, 1.0 - alpha / 2.0);
  return result;
}

}  // namespace preylab::stats
