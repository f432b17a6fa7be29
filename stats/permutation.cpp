#include "stats/permutation.hpp"

#include <boost/math/special_functions/beta.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include "stats/rng.hpp"

namespace preylab::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxEnumerationPairs = 24;   // N 2^N additions: 4e8 at 24
constexpr int kAutomaticEnumeration = 16;  // automatic: enumeration up to here (N 2^N adds)
constexpr int kMaxMeetInMiddlePairs = 56;  // hard cap: 2^28 sums per half (2 GiB)
constexpr std::uint64_t kMonteCarloChunk = 1u << 16;  // resamples per RNG stream

// Counts of sign vectors whose positive-signed sum of |d| is >= / <= a threshold.
struct TailCounts {
  std::uint64_t at_least = 0;  // sum >= upper_threshold
  std::uint64_t at_most = 0;   // sum <= lower_threshold
};

// Reference implementation: every subset summed from scratch in index order (no running sum,
// so no drift over 2^N updates).
TailCounts enumerate_counts(std::span<const double> weights, double upper, double lower) {
  const auto n = weights.size();
  TailCounts counts;
  const std::uint64_t total = std::uint64_t{1} << n;
  for (std::uint64_t subset = 0; subset < total; ++subset) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if ((subset >> i) & 1U)
        sum += weights[i];
    }
    counts.at_least += sum >= upper ? 1U : 0U;
    counts.at_most += sum <= lower ? 1U : 0U;
  }
  return counts;
}

// All 2^m subset sums of `weights`, sorted, built by merging L with L + w for each weight
// (O(2^m) per weight, no sort).
void sorted_subset_sums_into(const double* weights, std::size_t m, std::vector<double>& sums,
                             std::vector<double>& merged) {
  sums.assign(1, 0.0);
  sums.reserve(std::size_t{1} << m);
  merged.reserve(std::size_t{1} << m);
  for (std::size_t i = 0; i < m; ++i) {
    const double w = weights[i];
    merged.clear();
    std::size_t a = 0;
    std::size_t b = 0;
    const std::size_t size = sums.size();
    while (a < size && b < size) {
      const double shifted = sums[b] + w;
      if (sums[a] <= shifted) {
        merged.push_back(sums[a++]);
      } else {
        merged.push_back(shifted);
        ++b;
      }
    }
    while (a < size)
      merged.push_back(sums[a++]);
    while (b < size)
      merged.push_back(sums[b++] + w);
    sums.swap(merged);
  }
}

std::vector<double> sorted_subset_sums(const double* weights, std::size_t m) {
  std::vector<double> sums;
  std::vector<double> merged;
  sorted_subset_sums_into(weights, m, sums, merged);
  return sums;
}

// Meet in the middle: sorted half-sums L and R, then a two-pointer count of pairs with
// l + r >= upper (and l + r <= lower). O(2^(N/2)) time and memory.
TailCounts count_pairs(const std::vector<double>& left, const std::vector<double>& right,
                       double upper, double lower);

TailCounts meet_in_middle_counts(std::span<const double> weights, double upper, double lower) {
  const std::size_t half = weights.size() / 2;
  const auto left = sorted_subset_sums(weights.data(), half);
  const auto right = sorted_subset_sums(weights.data() + half, weights.size() - half);
  return count_pairs(left, right, upper, lower);
}

// The same count with the half-sums in the workspace (no allocation once grown).
TailCounts meet_in_middle_counts(std::span<const double> weights, double upper, double lower,
                                 SignFlipWorkspace& workspace) {
  const std::size_t half = weights.size() / 2;
  sorted_subset_sums_into(weights.data(), half, workspace.left, workspace.merged);
  sorted_subset_sums_into(weights.data() + half, weights.size() - half, workspace.right,
                          workspace.merged);
  return count_pairs(workspace.left, workspace.right, upper, lower);
}

TailCounts count_pairs(const std::vector<double>& left, const std::vector<double>& right,
                       double upper, double lower) {
  TailCounts counts;
  // For ascending l, the first r with l + r >= upper moves left.
  std::size_t j = right.size();
  for (double l : left) {
    while (j > 0 && l + right[j - 1] >= upper)
      --j;
    counts.at_least += right.size() - j;
  }
  // For ascending l, the number of r with l + r <= lower shrinks.
  std::size_t count_le = right.size();
  for (double l : left) {
    while (count_le > 0 && l + right[count_le - 1] > lower)
      --count_le;
    counts.at_most += count_le;
  }
  return counts;
}

struct MonteCarloCounts {
  std::uint64_t at_least = 0;
  std::uint64_t at_most = 0;
};

// Monte Carlo over random sign vectors. The |d| are grouped by 8 with a 256-entry table of
// subset sums per group, so one resample costs N/8 table look-ups indexed by random bytes.
// Resamples come in fixed chunks of kMonteCarloChunk, chunk c drawing from stream c of the
// seed, and the sum of a resample is always added in group order: the counts depend only on
// (data, B, seed), not on the thread count or the build type.
double combine_tails(Alternative alternative, double p_greater, double p_less);

// `stop_above` (one thread only): the draws stop as soon as the p-value of `alternative` from
// the counts so far, (count + 1) / (B + 1), exceeds it — the counts only grow, so the p-value of
// all B draws would exceed it too. The counts are then those of the draws made.
MonteCarloCounts monte_carlo_counts(std::span<const double> weights, double upper, double lower,
                                    std::uint64_t resamples, std::uint64_t seed, int threads,
                                    SignFlipWorkspace& workspace,
                                    Alternative alternative = Alternative::two_sided,
                                    double stop_above = std::numeric_limits<double>::infinity()) {
  const std::size_t groups = (weights.size() + 7) / 8;
  auto& tables = workspace.tables;
  tables.resize(groups);
  for (std::size_t g = 0; g < groups; ++g) {
    for (unsigned mask = 0; mask < 256; ++mask) {
      double sum = 0.0;
      for (std::size_t bit = 0; bit < 8; ++bit) {
        const std::size_t i = g * 8 + bit;
        if (i < weights.size() && ((mask >> bit) & 1U))
          sum += weights[i];
      }
      tables[g][mask] = sum;
    }
  }
  const std::size_t words = (groups + 7) / 8;
  const std::uint64_t chunks = (resamples + kMonteCarloChunk - 1) / kMonteCarloChunk;

  const double denominator = static_cast<double>(resamples) + 1.0;
  const bool may_stop = stop_above < 1.0 && threads <= 1;
  // counts + before: the counts of every draw so far (before: of the chunks already run).
  auto run_chunk = [&](std::uint64_t chunk, std::vector<std::uint64_t>& bits,
                       const MonteCarloCounts& before, bool& stopped) {
    Xoshiro256 rng(seed, chunk);
    const std::uint64_t begin = chunk * kMonteCarloChunk;
    const std::uint64_t end = std::min(resamples, begin + kMonteCarloChunk);
    bits.resize(words);
    MonteCarloCounts counts;
    std::uint64_t r = begin;
    // Up to 64 pairs a resample is one draw: four resamples are summed side by side (their adds
    // are independent chains), each in group order, then counted in order — the same sums and
    // counts as one at a time.
    constexpr std::uint64_t kSideBySide = 4;
    const bool one_word = words == 1;
    std::array<double, kSideBySide> block{};
    std::uint64_t in_block = 0;
    for (; r < end; ++r) {
      double sum = 0.0;
      if (one_word) {
        const std::uint64_t at = (r - begin) % kSideBySide;
        if (at == 0) {
          in_block = std::min(kSideBySide, end - r);
          std::array<std::uint64_t, kSideBySide> draw{};
          for (std::uint64_t k = 0; k < in_block; ++k)
            draw[k] = rng.next();
          block.fill(0.0);
          for (std::size_t g = 0; g < groups; ++g) {
            for (std::uint64_t k = 0; k < kSideBySide; ++k)
              block[k] += tables[g][(draw[k] >> (8 * g)) & 0xFFU];
          }
        }
        sum = block[at];
      } else {
        for (auto& word : bits)
          word = rng.next();
        for (std::size_t g = 0; g < groups; ++g) {
          const auto byte = static_cast<unsigned>((bits[g / 8] >> (8 * (g % 8))) & 0xFFU);
          sum += tables[g][byte];
        }
      }
      const bool high = sum >= upper;
      const bool low = sum <= lower;
      counts.at_least += high ? 1U : 0U;
      counts.at_most += low ? 1U : 0U;
      if (may_stop && (high || low) &&
          combine_tails(alternative,
                        static_cast<double>(before.at_least + counts.at_least + 1) / denominator,
                        static_cast<double>(before.at_most + counts.at_most + 1) / denominator) >
              stop_above) {
        stopped = true;
        break;
      }
    }
    return counts;
  };

  MonteCarloCounts total;
  const auto workers = static_cast<std::uint64_t>(std::max(1, threads));
  if (workers == 1 || chunks == 1) {
    bool stopped = false;
    for (std::uint64_t c = 0; c < chunks && !stopped; ++c) {
      const MonteCarloCounts counts = run_chunk(c, workspace.bits, total, stopped);
      total.at_least += counts.at_least;
      total.at_most += counts.at_most;
    }
    return total;
  }
  std::vector<MonteCarloCounts> per_chunk(chunks);
  std::vector<std::thread> pool;
  for (std::uint64_t w = 0; w < std::min(workers, chunks); ++w) {
    pool.emplace_back([&, w] {
      std::vector<std::uint64_t> bits;
      bool never = false;  // stop_above is for one thread only
      for (std::uint64_t c = w; c < chunks; c += workers)
        per_chunk[c] = run_chunk(c, bits, MonteCarloCounts{}, never);
    });
  }
  for (auto& thread : pool)
    thread.join();
  for (const auto& counts : per_chunk) {
    total.at_least += counts.at_least;
    total.at_most += counts.at_most;
  }
  return total;
}

double combine_tails(Alternative alternative, double p_greater, double p_less) {
  switch (alternative) {
    case Alternative::greater:
      return p_greater;
    case Alternative::less:
      return p_less;
    case Alternative::two_sided:
      return std::min(1.0, 2.0 * std::min(p_greater, p_less));
  }
  return p_greater;
}

// The algorithm `options.method` stands for at n pairs, or an error message when it cannot run.
struct ResolvedMethod {
  PermutationMethod method = PermutationMethod::monte_carlo;
  std::string error;
};
ResolvedMethod resolve_method(const PermutationOptions& options, int n) {
  ResolvedMethod resolved{options.method, {}};
  if (options.method == PermutationMethod::automatic ||
      options.method == PermutationMethod::exact) {
    if (n <= kAutomaticEnumeration) {
      resolved.method = PermutationMethod::exact_enumeration;
    } else if (n <= std::min(options.max_exact_pairs, kMaxMeetInMiddlePairs)) {
      resolved.method = PermutationMethod::exact_meet_in_middle;
    } else if (options.method == PermutationMethod::exact) {
      resolved.error = "exact test limited to " +
                       std::to_string(std::min(options.max_exact_pairs, kMaxMeetInMiddlePairs)) +
                       " pairs, have " + std::to_string(n) + "; use Monte Carlo";
    } else {
      resolved.method = PermutationMethod::monte_carlo;
    }
  }
  if (resolved.method == PermutationMethod::exact_enumeration && n > kMaxEnumerationPairs) {
    resolved.error = "enumeration limited to " + std::to_string(kMaxEnumerationPairs) + " pairs";
  }
  if (resolved.method == PermutationMethod::exact_meet_in_middle && n > kMaxMeetInMiddlePairs) {
    resolved.error =
        "meet-in-the-middle limited to " + std::to_string(kMaxMeetInMiddlePairs) + " pairs";
  }
  if (resolved.method == PermutationMethod::monte_carlo && options.resamples == 0)
    resolved.error = "resamples must be >= 1";
  return resolved;
}

// Clopper-Pearson interval of a binomial proportion x / n at `level`.
std::pair<double, double> clopper_pearson(std::uint64_t x, std::uint64_t n, double level) {
  const double alpha = 1.0 - level;
  const auto xd = static_cast<double>(x);
  const auto nd = static_cast<double>(n);
  const double low = x == 0 ? 0.0 : boost::math::ibeta_inv(xd, nd - xd + 1.0, alpha / 2.0);
  const double high = x == n ? 1.0 : boost::math::ibeta_inv(xd + 1.0, nd - xd, 1.0 - alpha / 2.0);
  return {low, high};
}

PermutationResult run_sign_flip(const std::vector<double>& differences,
                                const PermutationOptions& options) {
  PermutationResult result;
  result.alternative = options.alternative;
  result.n_pairs = static_cast<int>(differences.size());
  const int n = result.n_pairs;
  auto fail = [&](Status status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.p_value = result.ci_low = result.ci_high = result.floor_p = kNaN;
    return result;
  };
  if (n == 0)
    return fail(Status::invalid_input, "no pairs");
  std::vector<double> weights(differences.size());
  double total = 0.0;
  for (std::size_t i = 0; i < differences.size(); ++i) {
    const double d = differences[i];
    if (!std::isfinite(d)) {
      return fail(Status::invalid_input,
                  "difference " + std::to_string(i + 1) + " is not a finite number");
    }
    weights[i] = std::abs(d);
    total += weights[i];
    result.statistic += d;
    if (d > 0.0)
      result.positive_sum += d;
    if (d == 0.0)
      ++result.n_zero;
  }
  const double tolerance = kRelativeTieTolerance * total;
  const double upper = result.positive_sum - tolerance;
  const double lower = result.positive_sum + tolerance;
  // The most extreme sign vector: every |d| positive (its mirror for `less`).
  const double extreme_upper = total - tolerance;

  const ResolvedMethod resolved = resolve_method(options, n);
  if (!resolved.error.empty()) {
    return fail(options.resamples == 0 && resolved.method == PermutationMethod::monte_carlo
                    ? Status::invalid_input
                    : Status::infeasible,
                resolved.error);
  }
  const PermutationMethod method = resolved.method;
  auto combine = [&](double p_greater, double p_less) {
    return combine_tails(options.alternative, p_greater, p_less);
  };
  SignFlipWorkspace workspace;

  if (method == PermutationMethod::monte_carlo) {
    result.method = "monte-carlo";
    result.algorithm = "monte-carlo";
    result.resamples = options.resamples;
    result.seed = options.seed;
    const auto counts = monte_carlo_counts(weights, upper, lower, options.resamples, options.seed,
                                           options.threads, workspace);
    const double denominator = static_cast<double>(options.resamples) + 1.0;
    const double p_greater = (static_cast<double>(counts.at_least) + 1.0) / denominator;
    const double p_less = (static_cast<double>(counts.at_most) + 1.0) / denominator;
    result.p_value = combine(p_greater, p_less);
    std::uint64_t b = counts.at_least;
    if (options.alternative == Alternative::less ||
        (options.alternative == Alternative::two_sided && counts.at_most < counts.at_least)) {
      b = counts.at_most;
    }
    result.count_extreme = b;
    auto [low, high] = clopper_pearson(b, options.resamples, options.ci_level);
    const double factor = options.alternative == Alternative::two_sided ? 2.0 : 1.0;
    result.ci_low = std::min(1.0, factor * low);
    result.ci_high = std::min(1.0, factor * high);
    // The data's own exact floor: sign vectors tied with the most extreme one are at least the
    // 2^zeros vectors that differ only at zero differences.
    const double data_floor = std::ldexp(1.0, result.n_zero - n);
    result.floor_p = std::max(combine(data_floor, data_floor), 1.0 / denominator);
    return result;
  }

  result.method = "exact";
  const bool enumerate = method == PermutationMethod::exact_enumeration;
  result.algorithm = enumerate ? "enumeration" : "meet-in-the-middle";
  const auto counts = enumerate ? enumerate_counts(weights, upper, lower)
                                : meet_in_middle_counts(weights, upper, lower);
  const double p_greater = std::ldexp(static_cast<double>(counts.at_least), -n);
  const double p_less = std::ldexp(static_cast<double>(counts.at_most), -n);
  result.p_value = combine(p_greater, p_less);
  result.count_extreme = options.alternative == Alternative::greater ? counts.at_least
                         : options.alternative == Alternative::less
                             ? counts.at_most
                             : std::min(counts.at_least, counts.at_most);
  result.ci_low = result.ci_high = result.p_value;
  // Floor: sign vectors within `tolerance` of the all-positive one are those that flip only
  // weights <= tolerance (zeros above all) with a flipped total <= tolerance.
  std::vector<double> negligible;
  for (double w : weights) {
    if (w <= tolerance)
      negligible.push_back(w);
  }
  std::uint64_t floor_count = 0;
  if (negligible.size() <= static_cast<std::size_t>(kAutomaticEnumeration)) {
    floor_count =
        enumerate_counts(negligible, std::numeric_limits<double>::infinity(), tolerance).at_most;
  } else {
    floor_count = (enumerate ? enumerate_counts(weights, extreme_upper, -1.0)
                             : meet_in_middle_counts(weights, extreme_upper, -1.0))
                      .at_least;
  }
  // By symmetry the lower tail's extreme count equals the upper tail's.
  const double floor_one_sided = std::ldexp(static_cast<double>(floor_count), -n);
  result.floor_p = combine(floor_one_sided, floor_one_sided);
  return result;
}

}  // namespace

double sign_flip_p_value(std::span<const double> differences, const PermutationOptions& options,
                         SignFlipWorkspace& workspace, double stop_above) {
  const auto n = static_cast<int>(differences.size());
  if (n == 0)
    return kNaN;
  // Same arithmetic, in the same order, as run_sign_flip: equal p-values bit for bit.
  workspace.weights.resize(differences.size());
  double total = 0.0;
  double positive_sum = 0.0;
  for (std::size_t i = 0; i < differences.size(); ++i) {
    const double d = differences[i];
    if (!std::isfinite(d))
      return kNaN;
    workspace.weights[i] = std::abs(d);
    total += workspace.weights[i];
    if (d > 0.0)
      positive_sum += d;
  }
  const double tolerance = kRelativeTieTolerance * total;
  const double upper = positive_sum - tolerance;
  const double lower = positive_sum + tolerance;
  const ResolvedMethod resolved = resolve_method(options, n);
  if (!resolved.error.empty())
    return kNaN;
  const std::span<const double> weights(workspace.weights);
  if (resolved.method == PermutationMethod::monte_carlo) {
    const auto counts = monte_carlo_counts(weights, upper, lower, options.resamples, options.seed,
                                           1, workspace, options.alternative, stop_above);
    const double denominator = static_cast<double>(options.resamples) + 1.0;
    return combine_tails(options.alternative,
                         (static_cast<double>(counts.at_least) + 1.0) / denominator,
                         (static_cast<double>(counts.at_most) + 1.0) / denominator);
  }
  // Exact: the sign vectors are counted by meet in the middle at every N (O(2^(N/2)) instead of
  // the reference enumeration's N 2^N); both count the same vectors, since sums that differ
  // only by rounding are ties within the tolerance (tests/stats/fast_path_test.cpp).
  const auto counts = meet_in_middle_counts(weights, upper, lower, workspace);
  return combine_tails(options.alternative, std::ldexp(static_cast<double>(counts.at_least), -n),
                       std::ldexp(static_cast<double>(counts.at_most), -n));
}

PermutationResult paired_permutation_test(const Sample& a, const Sample& b,
                                          const PermutationOptions& options) {
  if (a.size() != b.size()) {
    PermutationResult result;
    result.alternative = options.alternative;
    result.status = Status::invalid_input;
    result.message = "samples differ in length (" + std::to_string(a.size()) + " vs " +
                     std::to_string(b.size()) + ")";
    result.p_value = result.ci_low = result.ci_high = result.floor_p = kNaN;
    return result;
  }
  std::vector<double> differences(static_cast<std::size_t>(a.size()));
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    differences[static_cast<std::size_t>(i)] = a(i) - b(i);
  }
  return run_sign_flip(differences, options);
}

PermutationResult sign_flip_test(const Sample& differences, double shift,
                                 const PermutationOptions& options) {
  std::vector<double> shifted(static_cast<std::size_t>(differences.size()));
  for (Eigen::Index i = 0; i < differences.size(); ++i) {
    shifted[static_cast<std::size_t>(i)] = differences(i) - shift;
  }
  return run_sign_flip(shifted, options);
}

}  // namespace preylab::stats
