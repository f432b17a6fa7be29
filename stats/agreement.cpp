#include "stats/agreement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "stats/rng.hpp"

namespace preylab::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

int sign_of(double value) {
  return (value > 0.0) - (value < 0.0);
}

std::vector<double> sorted_finite(const Sample& sample) {
  std::vector<double> values;
  for (Eigen::Index i = 0; i < sample.size(); ++i) {
    if (!std::isnan(sample(i)))
      values.push_back(sample(i));
  }
  std::sort(values.begin(), values.end());
  return values;
}

// Calls visit(value, Fx, Fy) at every distinct value of the pooled sample, with the empirical
// CDFs just after it.
template <class Visit>
void walk_cdfs(const std::vector<double>& x, const std::vector<double>& y, Visit visit) {
  std::size_t i = 0;
  std::size_t j = 0;
  const auto nx = static_cast<double>(x.size());
  const auto ny = static_cast<double>(y.size());
  while (i < x.size() || j < y.size()) {
    const double value = (j == y.size() || (i < x.size() && x[i] <= y[j])) ? x[i] : y[j];
    while (i < x.size() && x[i] == value)
      ++i;
    while (j < y.size() && y[j] == value)
      ++j;
    visit(value, static_cast<double>(i) / nx, static_cast<double>(j) / ny);
  }
}

// walk_cdfs over the two samples' non-missing values; false (nothing visited) when either has
// none, where a distance between them is undefined.
template <class Visit>
bool walk_sample_cdfs(const Sample& x, const Sample& y, Visit visit) {
  const auto xs = sorted_finite(x);
  const auto ys = sorted_finite(y);
  if (xs.empty() || ys.empty())
    return false;
  walk_cdfs(xs, ys, visit);
  return true;
}

}  // namespace

KendallResult kendall_tau_b(const Sample& x, const Sample& y, const KendallOptions& options) {
  KendallResult result;
  result.method = "exact-permutation";
  result.n_items = static_cast<int>(x.size());
  const int n = result.n_items;
  auto fail = [&](Status status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.tau_b = result.p_value = kNaN;
    return result;
  };
  if (x.size() != y.size())
    return fail(Status::invalid_input, "x and y differ in length");
  if (n < 2)
    return fail(Status::invalid_input, "need at least 2 items");
  if (!x.array().isFinite().all() || !y.array().isFinite().all()) {
    return fail(Status::invalid_input, "x and y must be finite");
  }
  const auto un = static_cast<std::size_t>(n);
  // Pair signs of x, fixed; y is permuted.
  std::vector<int> x_sign(un * un);
  long tied_x = 0;
  long tied_y = 0;
  for (std::size_t i = 0; i < un; ++i) {
    for (std::size_t j = i + 1; j < un; ++j) {
      x_sign[i * un + j] =
          sign_of(x(static_cast<Eigen::Index>(i)) - x(static_cast<Eigen::Index>(j)));
      tied_x += x_sign[i * un + j] == 0 ? 1 : 0;
      tied_y += y(static_cast<Eigen::Index>(i)) == y(static_cast<Eigen::Index>(j)) ? 1 : 0;
    }
  }
  const long pairs = static_cast<long>(n) * (n - 1) / 2;
  const double denominator =
      std::sqrt(static_cast<double>(pairs - tied_x) * static_cast<double>(pairs - tied_y));
  if (denominator == 0.0)
    return fail(Status::undefined, "x or y is constant: tau-b undefined");

  auto score = [&](const std::vector<double>& ys) {
    long s = 0;
    for (std::size_t i = 0; i < un; ++i) {
      for (std::size_t j = i + 1; j < un; ++j)
        s += static_cast<long>(x_sign[i * un + j]) * sign_of(ys[i] - ys[j]);
    }
    return s;
  };
  std::vector<double> ys(y.data(), y.data() + y.size());
  const long observed = score(ys);
  result.tau_b = static_cast<double>(observed) / denominator;
  auto is_extreme = [&](long s) {
    switch (options.alternative) {
      case Alternative::greater:
        return s >= observed;
      case Alternative::less:
        return s <= observed;
      case Alternative::two_sided:
        return std::labs(s) >= std::labs(observed);
    }
    return false;
  };
  if (n > options.max_exact_items && options.resamples > 0) {
    // Monte Carlo: Fisher-Yates shuffles of y from the seed.
    result.method = "monte-carlo-permutation";
    Xoshiro256 rng(options.seed);
    std::vector<double> permuted = ys;
    long long as_extreme = 0;
    for (std::uint64_t r = 0; r < options.resamples; ++r) {
      for (std::size_t i = un - 1; i > 0; --i)
        std::swap(permuted[i], permuted[rng.below(i + 1)]);
      as_extreme += is_extreme(score(permuted)) ? 1 : 0;
    }
    result.orderings = static_cast<long long>(options.resamples);
    result.p_value =
        (1.0 + static_cast<double>(as_extreme)) / (1.0 + static_cast<double>(options.resamples));
    return result;
  }
  if (n > options.max_exact_items) {
    result.status = Status::infeasible;
    result.message =
        "exact permutation p limited to " + std::to_string(options.max_exact_items) + " items";
    result.p_value = kNaN;
    return result;
  }
  // Integer scores (concordant - discordant) compare exactly; every one of the K! orderings
  // of y (ties included as distinct orderings) is equally likely under independence.
  std::vector<std::size_t> order(un);
  std::iota(order.begin(), order.end(), 0);
  long long as_extreme = 0;
  long long total = 0;
  std::vector<double> permuted(un);
  do {
    for (std::size_t i = 0; i < un; ++i)
      permuted[i] = ys[order[i]];
    const bool extreme = is_extreme(score(permuted));
    as_extreme += extreme ? 1 : 0;
    ++total;
  } while (std::next_permutation(order.begin(), order.end()));
  result.orderings = total;
  result.p_value = static_cast<double>(as_extreme) / static_cast<double>(total);
  return result;
}

double pearson_correlation(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size() || x.size() < 2)
    return kNaN;
  const auto n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0.0;
  double sxx = 0.0;
  double syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx == 0.0 || syy == 0.0)
    return kNaN;
  return sxy / std::sqrt(sxx * syy);
}

double wasserstein1_distance(const Sample& x, const Sample& y) {
  double distance = 0.0;
  double previous_value = 0.0;
  double previous_gap = 0.0;
  bool first = true;
  const bool defined = walk_sample_cdfs(x, y, [&](double value, double fx, double fy) {
    if (!first)
      distance += previous_gap * (value - previous_value);
    first = false;
    previous_value = value;
    previous_gap = std::abs(fx - fy);
  });
  return defined ? distance : kNaN;
}

SplitDistances::SplitDistances(std::span<const std::span<const double>> groups) {
  for (const auto& group : groups) {
    for (double v : group) {
      if (!std::isnan(v))
        distinct_.push_back(v);
    }
  }
  std::sort(distinct_.begin(), distinct_.end());
  distinct_.erase(std::unique(distinct_.begin(), distinct_.end()), distinct_.end());
  pooled_count_.assign(distinct_.size(), 0);
  group_begin_.push_back(0);
  for (const auto& group : groups) {
    for (double v : group) {
      if (std::isnan(v))
        continue;
      const auto at = static_cast<std::uint32_t>(
          std::lower_bound(distinct_.begin(), distinct_.end(), v) - distinct_.begin());
      value_index_.push_back(at);
      ++pooled_count_[at];
    }
    group_begin_.push_back(static_cast<std::uint32_t>(value_index_.size()));
  }
}

SplitDistances::Distances SplitDistances::operator()(std::span<const std::uint8_t> in_y) {
  y_count_.assign(distinct_.size(), 0);
  std::size_t y_size = 0;
  for (std::size_t g = 0; g + 1 < group_begin_.size(); ++g) {
    if (!in_y[g])
      continue;
    for (std::uint32_t k = group_begin_[g]; k < group_begin_[g + 1]; ++k)
      ++y_count_[value_index_[k]];
    y_size += group_begin_[g + 1] - group_begin_[g];
  }
  const std::size_t x_size = value_index_.size() - y_size;
  if (x_size == 0 || y_size == 0)
    return {kNaN, kNaN};
  // walk_cdfs over the distinct pooled values, as wasserstein1_distance and ks_distance do.
  const auto nx = static_cast<double>(x_size);
  const auto ny = static_cast<double>(y_size);
  std::size_t i = 0;
  std::size_t j = 0;
  Distances out;
  double previous_value = 0.0;
  double previous_gap = 0.0;
  for (std::size_t k = 0; k < distinct_.size(); ++k) {
    j += y_count_[k];
    i += pooled_count_[k] - y_count_[k];
    const double gap = std::abs(static_cast<double>(i) / nx - static_cast<double>(j) / ny);
    if (k > 0)
      out.wasserstein1 += previous_gap * (distinct_[k] - previous_value);
    previous_value = distinct_[k];
    previous_gap = gap;
    out.ks = std::max(out.ks, gap);
  }
  return out;
}

double ks_distance(const Sample& x, const Sample& y) {
  double distance = 0.0;
  const bool defined = walk_sample_cdfs(x, y, [&](double, double fx, double fy) {
    distance = std::max(distance, std::abs(fx - fy));
  });
  return defined ? distance : kNaN;
}

}  // namespace preylab::stats
