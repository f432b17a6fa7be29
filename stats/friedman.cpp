#include "stats/friedman.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <unordered_map>
#include <vector>

namespace preylab::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double chi_square_upper(double statistic, double df) {
  if (!std::isfinite(statistic))
    return kNaN;
  if (statistic <= 0.0)
    return 1.0;
  const boost::math::chi_squared_distribution<double> dist(df);
  return boost::math::cdf(boost::math::complement(dist, statistic));
}

// Exact conditional null distribution: within each block every arrangement of its (tied)
// midranks over the k treatments is equally likely. Dynamic programming over rank-sum vectors,
// kept sorted (the null law is exchangeable over treatments, so sorting loses nothing and cuts
// the state space by up to k!). Ranks are doubled so midranks stay integers and the statistic
// sum(R_j^2) compares exactly. Returns nullopt when the state count exceeds `max_states`.
// Kept out of line: inlined into its one small caller, GCC 12 compiles the state loop about 13 %
// slower (docs/benchmarks.md, "After splitting the long functions").
[[gnu::noinline]] std::optional<double> exact_friedman_p(
    const std::vector<std::vector<int>>& doubled_ranks, int k, std::int64_t observed_sum_squares,
    long max_states) {
  const auto n = static_cast<std::int64_t>(doubled_ranks.size());
  // Each doubled rank sum is at most 2 k n: pack k of them into 64 bits.
  const std::int64_t max_sum = 2 * static_cast<std::int64_t>(k) * n;
  int bits = 1;
  while ((std::int64_t{1} << bits) <= max_sum)
    ++bits;
  if (bits * k > 64)
    return std::nullopt;
  const std::uint64_t mask = (bits == 64) ? ~std::uint64_t{0} : ((std::uint64_t{1} << bits) - 1);

  auto encode = [&](const std::vector<std::int64_t>& sums) {
    std::uint64_t key = 0;
    for (std::int64_t s : sums)
      key = (key << bits) | static_cast<std::uint64_t>(s);
    return key;
  };
  auto decode = [&](std::uint64_t key, std::vector<std::int64_t>& sums) {
    for (int j = k - 1; j >= 0; --j) {
      sums[static_cast<std::size_t>(j)] = static_cast<std::int64_t>(key & mask);
      key >>= bits;
    }
  };

  std::unordered_map<std::uint64_t, double> current{{0, 1.0}};
  std::vector<std::int64_t> sums(static_cast<std::size_t>(k));
  std::vector<std::int64_t> next_sums(static_cast<std::size_t>(k));
  for (const auto& block : doubled_ranks) {
    // Distinct arrangements of this block's ranks, each with probability 1 / count.
    std::vector<std::vector<int>> arrangements;
    std::vector<int> arrangement = block;
    std::sort(arrangement.begin(), arrangement.end());
    do {
      arrangements.push_back(arrangement);
    } while (std::next_permutation(arrangement.begin(), arrangement.end()));
    const double weight = 1.0 / static_cast<double>(arrangements.size());

    std::unordered_map<std::uint64_t, double> next;
    next.reserve(std::min<std::size_t>(current.size() * arrangements.size(),
                                       static_cast<std::size_t>(max_states) + 1));
    for (const auto& [key, probability] : current) {
      decode(key, sums);
      for (const auto& ranks : arrangements) {
        for (std::size_t j = 0; j < sums.size(); ++j)
          next_sums[j] = sums[j] + ranks[j];
        std::sort(next_sums.begin(), next_sums.end());
        next[encode(next_sums)] += probability * weight;
      }
      if (static_cast<long>(next.size()) > max_states)
        return std::nullopt;
    }
    current = std::move(next);
  }

  double p = 0.0;
  for (const auto& [key, probability] : current) {
    decode(key, sums);
    std::int64_t sum_squares = 0;
    for (std::int64_t s : sums)
      sum_squares += s * s;
    if (sum_squares >= observed_sum_squares)
      p += probability;
  }
  return std::min(1.0, p);
}

}  // namespace

Eigen::VectorXd midranks(const Eigen::VectorXd& values) {
  const auto n = static_cast<std::size_t>(values.size());
  Eigen::VectorXd ranks(values.size());
  std::vector<std::size_t> order(n);
  midranks_into(std::span<const double>(values.data(), n), std::span<double>(ranks.data(), n),
                order);
  return ranks;
}

FriedmanStatistic friedman_statistic(std::span<const double> values, int k,
                                     FriedmanWorkspace& workspace) {
  FriedmanStatistic out;
  const auto uk = static_cast<std::size_t>(std::max(k, 0));
  const int n = k > 0 ? static_cast<int>(values.size() / uk) : 0;
  workspace.rank_sums.assign(uk, 0.0);
  if (k < 2 || n < 2)
    return out;
  workspace.ranks.resize(uk);
  workspace.order.resize(uk);
  workspace.sorted.resize(uk);
  // Midranks within blocks, and R's tie term sum (t^3 - t) over tie groups of every block.
  double tie_term = 0.0;
  for (int b = 0; b < n; ++b) {
    const auto row = values.subspan(static_cast<std::size_t>(b) * uk, uk);
    midranks_into(row, workspace.ranks, workspace.order);
    for (std::size_t j = 0; j < uk; ++j)
      workspace.rank_sums[j] += workspace.ranks[j];
    std::copy(row.begin(), row.end(), workspace.sorted.begin());
    std::sort(workspace.sorted.begin(), workspace.sorted.end());
    for (std::size_t start = 0; start < uk;) {
      std::size_t end = start + 1;
      while (end < uk && workspace.sorted[end] == workspace.sorted[start])
        ++end;
      const auto t = static_cast<double>(end - start);
      tie_term += t * t * t - t;
      start = end;
    }
  }
  out.tie_term = tie_term;
  // R: (12 * sum((colSums(r) - n * (k + 1) / 2)^2)) / (n * k * (k + 1) - sum(t^3 - t) / (k - 1))
  const double nd = n;
  const double kd = k;
  const double expected = nd * (kd + 1.0) / 2.0;
  double squares = 0.0;
  for (std::size_t j = 0; j < uk; ++j) {
    const double deviation = workspace.rank_sums[j] - expected;
    squares += deviation * deviation;
  }
  const double denominator = nd * kd * (kd + 1.0) - tie_term / (kd - 1.0);
  out.statistic_uncorrected = 12.0 * squares / (nd * kd * (kd + 1.0));
  if (denominator <= 0.0)
    return out;  // every block fully tied: 0/0, statistic and p stay NaN
  out.statistic = 12.0 * squares / denominator;
  out.p_value = chi_square_upper(out.statistic, kd - 1.0);
  return out;
}

namespace {

// Iman–Davenport's F from the uncorrected X² of n blocks and k treatments, on
// F(k − 1, (n − 1)(k − 1)), and its upper-tail p.
void set_iman_davenport(double nd, double kd, FriedmanResult& result) {
  const double x2u = result.statistic_uncorrected;
  result.iman_davenport_df1 = kd - 1.0;
  result.iman_davenport_df2 = (nd - 1.0) * (kd - 1.0);
  const double id_denominator = nd * (kd - 1.0) - x2u;
  if (id_denominator > 0.0) {
    result.iman_davenport_f = (nd - 1.0) * x2u / id_denominator;
    const boost::math::fisher_f_distribution<double> f_dist(result.iman_davenport_df1,
                                                            result.iman_davenport_df2);
    result.iman_davenport_p =
        result.iman_davenport_f <= 0.0
            ? 1.0
            : boost::math::cdf(boost::math::complement(f_dist, result.iman_davenport_f));
  } else {
    // Every block ranks the treatments alike (X^2 at its maximum): F is infinite.
    result.iman_davenport_f = std::numeric_limits<double>::infinity();
    result.iman_davenport_p = 0.0;
  }
}

// The exact p of the observed rank sums (values: n complete blocks of k, row by row), from the
// doubled midranks of each block; Status::infeasible past max_states rank-sum states.
void set_exact_p(const std::vector<double>& values, int n, int k, long max_states,
                 FriedmanResult& result) {
  std::int64_t observed = 0;
  for (int j = 0; j < k; ++j) {
    const auto doubled_sum = static_cast<std::int64_t>(std::llround(2.0 * result.rank_sums(j)));
    observed += doubled_sum * doubled_sum;
  }
  std::vector<std::vector<int>> doubled_ranks;
  std::vector<double> ranks(static_cast<std::size_t>(k));
  std::vector<std::size_t> order(static_cast<std::size_t>(k));
  for (int b = 0; b < n; ++b) {
    midranks_into(
        std::span<const double>(values).subspan(
            static_cast<std::size_t>(b) * static_cast<std::size_t>(k), static_cast<std::size_t>(k)),
        ranks, order);
    std::vector<int> doubled(static_cast<std::size_t>(k));
    for (std::size_t j = 0; j < doubled.size(); ++j)
      doubled[j] = static_cast<int>(std::lround(2.0 * ranks[j]));
    doubled_ranks.push_back(std::move(doubled));
  }
  const auto exact = exact_friedman_p(doubled_ranks, k, observed, max_states);
  if (!exact) {
    result.status = Status::infeasible;
    result.message = "exact Friedman distribution too large for n = " + std::to_string(n) +
                     ", k = " + std::to_string(k) + " (more than " + std::to_string(max_states) +
                     " rank-sum states); use the chi-square method";
    result.p_value = kNaN;
    return;
  }
  result.p_value = *exact;
}

}  // namespace

FriedmanResult friedman_test(const BlockMatrix& blocks, const FriedmanOptions& options) {
  FriedmanResult result;
  result.method = options.method == FriedmanMethod::exact ? "exact" : "chi-square";
  result.k = static_cast<int>(blocks.cols());
  result.df = static_cast<double>(result.k - 1);

  std::vector<Eigen::Index> complete;
  for (Eigen::Index i = 0; i < blocks.rows(); ++i) {
    if (blocks.row(i).array().isNaN().any()) {
      ++result.n_dropped;
    } else if (!blocks.row(i).array().isFinite().all()) {
      result.status = Status::invalid_input;
      result.message = "block " + std::to_string(i + 1) + " holds an infinite value";
      result.statistic = result.p_value = result.p_chi_square = kNaN;
      return result;
    } else {
      complete.push_back(i);
    }
  }
  result.n_blocks = static_cast<int>(complete.size());
  const int n = result.n_blocks;
  const int k = result.k;
  auto fail = [&](Status status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.statistic = result.statistic_uncorrected = result.p_value = result.p_chi_square =
        result.kendall_w = result.iman_davenport_f = result.iman_davenport_p = kNaN;
    return result;
  };
  if (k < 2)
    return fail(Status::invalid_input, "need at least 2 treatments (columns)");
  if (n < 2) {
    return fail(Status::invalid_input, "need at least 2 complete blocks, have " +
                                           std::to_string(n) + " (" +
                                           std::to_string(result.n_dropped) + " dropped)");
  }

  // The statistic through the one Friedman code of stats/ (friedman_statistic), then the extras.
  std::vector<double> values(static_cast<std::size_t>(n) * static_cast<std::size_t>(k));
  for (int b = 0; b < n; ++b) {
    for (int j = 0; j < k; ++j) {
      values[static_cast<std::size_t>(b) * static_cast<std::size_t>(k) +
             static_cast<std::size_t>(j)] = blocks(complete[static_cast<std::size_t>(b)], j);
    }
  }
  FriedmanWorkspace workspace;
  const FriedmanStatistic core = friedman_statistic(values, k, workspace);
  result.tie_term = core.tie_term;
  result.ties_corrected = core.tie_term > 0.0;
  result.rank_sums =
      Eigen::Map<const Eigen::VectorXd>(workspace.rank_sums.data(), static_cast<Eigen::Index>(k));
  result.statistic_uncorrected = core.statistic_uncorrected;
  const double nd = n;
  const double kd = k;
  if (std::isnan(core.statistic)) {
    // Every block is fully tied: 0/0. Reported, not turned into a p-value.
    fail(Status::undefined, "every block is fully tied: the Friedman statistic is undefined (0/0)");
    result.df = kd - 1.0;
    return result;
  }
  result.statistic = core.statistic;
  result.p_chi_square = core.p_value;
  result.p_value = result.p_chi_square;
  result.kendall_w = result.statistic / (nd * (kd - 1.0));

  set_iman_davenport(nd, kd, result);

  if (result.n_dropped > 0) {
    result.message =
        std::to_string(result.n_dropped) +
        (result.n_dropped == 1 ? " incomplete block dropped" : " incomplete blocks dropped");
  }
  if (options.method == FriedmanMethod::exact)
    set_exact_p(values, n, k, options.max_exact_states, result);
  return result;
}

}  // namespace preylab::stats
