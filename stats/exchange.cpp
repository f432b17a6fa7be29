#include "stats/exchange.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "stats/permutation.hpp"
#include "stats/rng.hpp"

namespace preylab::stats {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// One relabelling of one unit: its discrepancy at shift 0 and the slope of the discrepancy in
// the shift (d*(Δ) = intercept − Δ · slope; the observed labelling has slope 1).
struct Relabelling {
  double intercept = 0.0;
  double slope = 0.0;
};

double mean_of(const std::vector<double>& v, std::size_t begin, std::size_t end) {
  double sum = 0.0;
  for (std::size_t i = begin; i < end; ++i)
    sum += v[i];
  return sum / static_cast<double>(end - begin);
}

bool unit_is_valid(const ExchangeUnit& unit) {
  if (unit.first.empty() || unit.second.empty() || unit.group < 0)
    return false;
  const auto finite = [](double v) { return std::isfinite(v); };
  return std::all_of(unit.first.begin(), unit.first.end(), finite) &&
         std::all_of(unit.second.begin(), unit.second.end(), finite);
}

double observed_discrepancy(const ExchangeUnit& unit) {
  return mean_of(unit.first, 0, unit.first.size()) - mean_of(unit.second, 0, unit.second.size());
}

// Variance of the unit's discrepancy over its relabellings (permutation-invariant): the
// difference of two sample means drawn without replacement from the unit's pooled runs,
// S / (N − 1) · (1/r + 1/m). For one run per source it is d².
double relabelling_variance(const ExchangeUnit& unit) {
  std::vector<double> all(unit.first);
  all.insert(all.end(), unit.second.begin(), unit.second.end());
  const double n = static_cast<double>(all.size());
  const double centre = mean_of(all, 0, all.size());
  double squares = 0.0;
  for (double v : all)
    squares += (v - centre) * (v - centre);
  const double r = static_cast<double>(unit.first.size());
  const double m = static_cast<double>(unit.second.size());
  return squares / (n - 1.0) * (1.0 / r + 1.0 / m);
}

double binomial(int n, int k) {
  double result = 1.0;
  for (int i = 1; i <= k; ++i)
    result = result * static_cast<double>(n - k + i) / static_cast<double>(i);
  return result;
}

// Every relabelling of a unit (which r of its N = r + m runs are called "first"), each equally
// likely under exchangeability; above `cap` of them, `cap` drawn at random from `random`.
std::vector<Relabelling> relabellings_of(const ExchangeUnit& unit, int cap, Xoshiro256& random) {
  const int r = static_cast<int>(unit.first.size());
  const int m = static_cast<int>(unit.second.size());
  const int n = r + m;
  std::vector<double> values(unit.first);
  values.insert(values.end(), unit.second.begin(), unit.second.end());
  std::vector<Relabelling> out;
  const double total = std::accumulate(values.begin(), values.end(), 0.0);
  auto add = [&](const std::vector<int>& chosen) {  // chosen: sorted indices called "first"
    double first_sum = 0.0;
    int originals = 0;  // chosen runs that are first-source runs
    for (int i : chosen) {
      first_sum += values[static_cast<std::size_t>(i)];
      originals += i < r ? 1 : 0;
    }
    const double first_mean = first_sum / r;
    const double second_mean = (total - first_sum) / m;
    out.push_back({first_mean - second_mean,
                   static_cast<double>(originals) / r - static_cast<double>(r - originals) / m});
  };
  if (binomial(n, r) <= cap) {
    std::vector<int> chosen(static_cast<std::size_t>(r));
    std::iota(chosen.begin(), chosen.end(), 0);
    while (true) {  // lexicographic combinations of r out of n
      add(chosen);
      int i = r - 1;
      while (i >= 0 && chosen[static_cast<std::size_t>(i)] == n - r + i)
        --i;
      if (i < 0)
        break;
      ++chosen[static_cast<std::size_t>(i)];
      for (int j = i + 1; j < r; ++j)
        chosen[static_cast<std::size_t>(j)] = chosen[static_cast<std::size_t>(j - 1)] + 1;
    }
    return out;
  }
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int draw = 0; draw < cap; ++draw) {
    std::iota(order.begin(), order.end(), 0);
    for (int i = 0; i < r; ++i) {  // partial Fisher–Yates: the first r positions
      const auto j = static_cast<std::size_t>(i) + random.below(static_cast<std::uint64_t>(n - i));
      std::swap(order[static_cast<std::size_t>(i)], order[j]);
    }
    std::vector<int> chosen(order.begin(), order.begin() + r);
    std::sort(chosen.begin(), chosen.end());
    add(chosen);
  }
  return out;
}

// Every unit's relabellings in one array: unit u owns relabellings[offset[u] .. offset[u + 1]).
struct Design {
  std::vector<Relabelling> relabellings;
  std::vector<std::size_t> offset{0};
  double patterns = 1.0;  // product of the units' relabelling counts
  [[nodiscard]] std::size_t units() const { return offset.size() - 1; }
  [[nodiscard]] std::size_t options(std::size_t u) const { return offset[u + 1] - offset[u]; }
};

Design design_of(std::span<const ExchangeUnit> units, const ExchangeOptions& options,
                 Xoshiro256& random) {
  Design design;
  for (const ExchangeUnit& unit : units) {
    const std::vector<Relabelling> own =
        relabellings_of(unit, options.max_unit_relabellings, random);
    design.relabellings.insert(design.relabellings.end(), own.begin(), own.end());
    design.offset.push_back(design.relabellings.size());
    design.patterns *= static_cast<double>(own.size());
  }
  return design;
}

// For every pattern (exact) or for `resamples` random patterns: on_unit(relabelling) for each
// unit in unit order with the relabelling it takes, then on_pattern(). Callers accumulate in
// unit order, so a pattern's sums do not depend on how the patterns are visited.
template <class OnUnit, class OnPattern>
void for_each_pattern(const Design& design, bool exact, std::uint64_t resamples, Xoshiro256& random,
                      OnUnit&& on_unit, OnPattern&& on_pattern) {
  const std::size_t units = design.units();
  const Relabelling* all = design.relabellings.data();
  if (exact) {
    std::vector<std::size_t> choice(units, 0);
    while (true) {
      for (std::size_t u = 0; u < units; ++u)
        on_unit(all[design.offset[u] + choice[u]]);
      on_pattern();
      std::size_t u = 0;
      while (u < units && ++choice[u] == design.options(u))
        choice[u++] = 0;
      if (u == units)
        break;
    }
    return;
  }
  // A unit with one run per source has two relabellings (a sign flip): it takes one bit of a
  // 64-bit draw instead of a draw of its own, which makes the usual design ~30× cheaper.
  std::uint64_t bits = 0;
  int bits_left = 0;
  for (std::uint64_t b = 0; b < resamples; ++b) {
    for (std::size_t u = 0; u < units; ++u) {
      const std::size_t options = design.options(u);
      std::size_t chosen = 0;
      if (options == 2) {
        if (bits_left == 0) {
          bits = random.next();
          bits_left = 64;
        }
        chosen = static_cast<std::size_t>(bits & 1U);
        bits >>= 1;
        --bits_left;
      } else {
        chosen = static_cast<std::size_t>(random.below(options));
      }
      on_unit(all[design.offset[u] + chosen]);
    }
    on_pattern();
  }
}

// A design whose every unit is one run per source (two relabellings: the observed labelling
// with slope 1 and the swapped one with slope −1), drawn by Monte Carlo: for_each_pattern gives
// unit u of pattern b bit b · units + u of the stream of 64-bit draws (least significant bit
// first). The sums below read that stream directly and run kLanes patterns side by side (the
// adds of one pattern are a chain that waits on itself); each pattern still adds its units in
// unit order, so every sum equals for_each_pattern's bit for bit.
bool is_sign_flip_design(const Design& design) {
  for (std::size_t u = 0; u < design.units(); ++u) {
    if (design.options(u) != 2 || design.relabellings[design.offset[u]].slope != 1.0 ||
        design.relabellings[design.offset[u] + 1].slope != -1.0)
      return false;
  }
  return true;
}

std::vector<std::uint64_t> sign_flip_bits(Xoshiro256& random, std::uint64_t resamples,
                                          std::size_t units) {
  std::vector<std::uint64_t> words((resamples * units + 63) / 64);
  for (auto& word : words)
    word = random.next();
  return words;
}

constexpr std::size_t kLanes = 4;

// visit(lane, unit, bit) for patterns first .. first + Lanes − 1, unit by unit.
template <std::size_t Lanes, class Visit>
void sign_flip_block(const std::vector<std::uint64_t>& words, std::uint64_t first,
                     std::size_t units, Visit&& visit) {
  for (std::size_t u = 0; u < units; ++u) {
    for (std::size_t lane = 0; lane < Lanes; ++lane) {
      const std::uint64_t at = (first + lane) * units + u;
      visit(lane, u, static_cast<std::size_t>((words[at >> 6] >> (at & 63U)) & 1U));
    }
  }
}

// Level test: intercept and slope of every pattern.
template <std::size_t Lanes>
void sign_flip_level_block(const Design& design, const std::vector<std::uint64_t>& words,
                           std::uint64_t first, std::vector<double>& intercepts,
                           std::vector<double>& slopes) {
  std::array<double, Lanes> sum{};
  std::array<std::int64_t, Lanes> swapped{};
  const Relabelling* all = design.relabellings.data();
  sign_flip_block<Lanes>(words, first, design.units(),
                         [&](std::size_t lane, std::size_t u, std::size_t bit) {
                           sum[lane] += all[2 * u + bit].intercept;
                           swapped[lane] += static_cast<std::int64_t>(bit);
                         });
  const auto units = static_cast<std::int64_t>(design.units());
  for (std::size_t lane = 0; lane < Lanes; ++lane) {
    intercepts.push_back(sum[lane]);
    // Σ of ±1 in any order is exact: (units − swapped) − swapped.
    slopes.push_back(static_cast<double>(units - 2 * swapped[lane]));
  }
}
}  // namespace

ExchangeLevelTest::ExchangeLevelTest(std::span<const ExchangeUnit> units,
                                     const ExchangeOptions& options) {
  build(units, options);
}

ExchangeLevelTest ExchangeLevelTest::paired(std::span<const double> differences,
                                            const ExchangeOptions& options) {
  std::vector<ExchangeUnit> units;
  units.reserve(differences.size());
  for (double d : differences)
    units.push_back({{d}, {0.0}, 0});
  ExchangeLevelTest test;
  test.build(units, options);
  return test;
}

void ExchangeLevelTest::build(std::span<const ExchangeUnit> units, const ExchangeOptions& options) {
  units_ = static_cast<int>(units.size());
  if (units.empty() || !std::all_of(units.begin(), units.end(), unit_is_valid)) {
    status_ = Status::invalid_input;
    return;
  }
  double magnitude = 0.0;
  for (const ExchangeUnit& unit : units) {
    const double d = observed_discrepancy(unit);
    observed_ += d;
    magnitude += std::abs(d);
  }
  estimate_ = observed_ / units_;
  tolerance_ = kRelativeTieTolerance * magnitude;
  Xoshiro256 random(options.seed);
  const Design design = design_of(units, options, random);
  exact_ = design.patterns <= options.max_exact_patterns;
  const std::size_t count = exact_ ? static_cast<std::size_t>(design.patterns) : options.resamples;
  intercept_.reserve(count);
  slope_.reserve(count);
  if (!exact_ && is_sign_flip_design(design)) {
    const std::vector<std::uint64_t> words =
        sign_flip_bits(random, options.resamples, design.units());
    std::uint64_t b = 0;
    for (; b + kLanes <= options.resamples; b += kLanes)
      sign_flip_level_block<kLanes>(design, words, b, intercept_, slope_);
    for (; b < options.resamples; ++b)
      sign_flip_level_block<1>(design, words, b, intercept_, slope_);
  } else {
    double a = 0.0, c = 0.0;
    for_each_pattern(
        design, exact_, options.resamples, random,
        [&](const Relabelling& unit) {
          a += unit.intercept;
          c += unit.slope;
        },
        [&] {
          intercept_.push_back(a);
          slope_.push_back(c);
          a = c = 0.0;
        });
  }
  // Group by slope (intercepts ascending inside a group) for the tail counts.
  const bool integer_slopes = std::all_of(slope_.begin(), slope_.end(), [&](double c) {
    return c == std::floor(c) && std::abs(c) <= static_cast<double>(units_);
  });
  if (integer_slopes) {
    // Sign flips: slopes are the integers −units … units, so bucket by slope (counting sort)
    // and sort only the intercepts of each bucket.
    const std::size_t buckets = 2 * static_cast<std::size_t>(units_) + 1;
    std::vector<std::size_t> start(buckets + 1, 0);
    auto bucket_of = [&](double c) { return static_cast<std::size_t>(c + units_); };
    for (double c : slope_)
      ++start[bucket_of(c) + 1];
    for (std::size_t k = 0; k < buckets; ++k)
      start[k + 1] += start[k];
    sorted_intercept_.resize(intercept_.size());
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t b = 0; b < intercept_.size(); ++b)
      sorted_intercept_[fill[bucket_of(slope_[b])]++] = intercept_[b];
    for (std::size_t k = 0; k < buckets; ++k) {
      if (start[k] == start[k + 1])
        continue;
      std::sort(sorted_intercept_.begin() + static_cast<std::ptrdiff_t>(start[k]),
                sorted_intercept_.begin() + static_cast<std::ptrdiff_t>(start[k + 1]));
      groups_.push_back({static_cast<double>(k) - units_, start[k], start[k + 1]});
    }
  } else {
    std::vector<std::pair<double, double>> by_slope(intercept_.size());  // (slope, intercept)
    for (std::size_t b = 0; b < intercept_.size(); ++b)
      by_slope[b] = {slope_[b], intercept_[b]};
    std::sort(by_slope.begin(), by_slope.end());
    sorted_intercept_.resize(by_slope.size());
    for (std::size_t i = 0; i < by_slope.size(); ++i) {
      sorted_intercept_[i] = by_slope[i].second;
      if (groups_.empty() || groups_.back().slope != by_slope[i].first)
        groups_.push_back({by_slope[i].first, i, i});
      groups_.back().end = i + 1;
    }
  }
}

std::uint64_t ExchangeLevelTest::relabellings() const {
  return intercept_.size();
}

double ExchangeLevelTest::tail(double shift, bool greater) const {
  if (status_ != Status::ok)
    return std::numeric_limits<double>::quiet_NaN();
  const double observed = observed_ - shift * units_;
  const double tol = tolerance_ + kRelativeTieTolerance * std::abs(shift) * units_;
  // Relabelling b is in the tail when intercept_b − shift · slope_b >= observed − tol (greater)
  // or <= observed + tol (less); within a slope group that value rises with the intercept.
  const double bound = greater ? observed - tol : observed + tol;
  std::uint64_t count = 0;
  for (const SlopeGroup& group : groups_) {
    const double moved = shift * group.slope;
    const auto begin = sorted_intercept_.begin() + static_cast<std::ptrdiff_t>(group.begin);
    const auto end = sorted_intercept_.begin() + static_cast<std::ptrdiff_t>(group.end);
    if (greater) {
      count += static_cast<std::uint64_t>(
          end - std::partition_point(begin, end, [&](double a) { return a - moved < bound; }));
    } else {
      count += static_cast<std::uint64_t>(
          std::partition_point(begin, end, [&](double a) { return a - moved <= bound; }) - begin);
    }
  }
  const auto total = static_cast<double>(intercept_.size());
  // Monte Carlo: the observed labelling counts as one of the draws (Phipson & Smyth 2010).
  return exact_ ? static_cast<double>(count) / total
                : (1.0 + static_cast<double>(count)) / (total + 1.0);
}

double ExchangeLevelTest::p_greater(double shift) const {
  return tail(shift, true);
}
double ExchangeLevelTest::p_less(double shift) const {
  return tail(shift, false);
}
double ExchangeLevelTest::p_two_sided(double shift) const {
  return std::min(1.0, 2.0 * std::min(p_greater(shift), p_less(shift)));
}

double ExchangeLevelTest::floor_p_two_sided() const {
  if (status_ != Status::ok)
    return std::numeric_limits<double>::quiet_NaN();
  const auto total = static_cast<double>(intercept_.size());
  return std::min(1.0, exact_ ? 2.0 / total : 2.0 / (total + 1.0));
}

namespace {
// Boundary of a monotone predicate between `inside` (true) and `outside` (false), to 1e-10
// relative. The p-values are step functions of the shift, so this finds the step.
template <class Pred>
double boundary(double inside, double outside, Pred holds) {
  for (int i = 0; i < 200; ++i) {
    if (std::abs(outside - inside) <= 1e-10 * std::max(1.0, std::abs(inside)))
      break;
    const double mid = 0.5 * (inside + outside);
    (holds(mid) ? inside : outside) = mid;
  }
  return 0.5 * (inside + outside);
}
}  // namespace

std::pair<double, double> ExchangeLevelTest::confidence_interval(double level) const {
  if (status_ != Status::ok)
    return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  const double alpha = 1.0 - level;
  // Far enough that every relabelling with slope < units has crossed the observed statistic:
  // beyond max |intercept − observed| / (units − slope) only the observed labelling remains.
  double reach = 1.0;
  for (std::size_t b = 0; b < intercept_.size(); ++b) {
    const double gap = units_ - slope_[b];
    if (gap > 1e-12)
      reach = std::max(reach, std::abs(intercept_[b] - observed_) / gap);
  }
  reach = 2.0 * reach + std::abs(estimate_) + 1.0;
  const auto kept = [&](double shift) { return p_two_sided(shift) > alpha; };
  double low = -kInf, high = kInf;
  if (!kept(estimate_ - reach))
    low = boundary(estimate_, estimate_ - reach, kept);
  if (!kept(estimate_ + reach))
    high = boundary(estimate_, estimate_ + reach, kept);
  return {low, high};
}

double ExchangeLevelTest::tost_p(double margin) const {
  return std::max(p_greater(-margin), p_less(margin));
}

double ExchangeLevelTest::smallest_equivalence_margin(double alpha) const {
  if (status_ != Status::ok)
    return std::numeric_limits<double>::quiet_NaN();
  double reach = 1.0;
  for (std::size_t b = 0; b < intercept_.size(); ++b) {
    const double gap = units_ - slope_[b];
    if (gap > 1e-12)
      reach = std::max(reach, std::abs(intercept_[b] - observed_) / gap);
  }
  const double wide = 2.0 * reach + 2.0 * std::abs(estimate_) + 1.0;
  const auto passes = [&](double margin) { return tost_p(margin) <= alpha; };
  if (!passes(wide))
    return kInf;
  if (passes(0.0))
    return 0.0;
  return boundary(wide, 0.0, passes);
}

ExchangeInteractionResult exchange_interaction_test(std::span<const ExchangeUnit> units,
                                                    const ExchangeOptions& options) {
  ExchangeInteractionResult result;
  result.units = static_cast<int>(units.size());
  if (units.empty() || !std::all_of(units.begin(), units.end(), unit_is_valid)) {
    result.status = Status::invalid_input;
    return result;
  }
  int groups = 0;
  for (const ExchangeUnit& unit : units)
    groups = std::max(groups, unit.group + 1);
  std::vector<double> weight(static_cast<std::size_t>(groups), 0.0);  // V_g
  std::vector<double> observed(static_cast<std::size_t>(groups), 0.0);
  double magnitude = 0.0;
  for (const ExchangeUnit& unit : units) {
    weight[static_cast<std::size_t>(unit.group)] += relabelling_variance(unit);
    const double d = observed_discrepancy(unit);
    observed[static_cast<std::size_t>(unit.group)] += d;
    magnitude += std::abs(d);
  }
  double total_weight = 0.0;
  for (double w : weight) {
    total_weight += w;
    result.groups += w > 0.0 ? 1 : 0;
  }
  // Q of per-group sums D_g: the chi-square of the groups minus its common-level part.
  const auto q_of = [&](const std::vector<double>& sums) {
    double chi = 0.0, level = 0.0;
    for (std::size_t g = 0; g < sums.size(); ++g) {
      if (weight[g] <= 0.0)
        continue;
      chi += sums[g] * sums[g] / weight[g];
      level += sums[g];
    }
    return std::max(0.0, chi - level * level / total_weight);
  };
  result.statistic = q_of(observed);
  if (result.groups < 2) {  // nothing to compare: every other group is constant
    result.status = Status::undefined;
    return result;
  }
  Xoshiro256 random(options.seed);
  const Design design = design_of(units, options, random);
  result.exact = design.patterns <= options.max_exact_patterns;
  const double tol = kRelativeTieTolerance * (result.statistic + magnitude);
  std::uint64_t count = 0, total = 0;
  if (!result.exact && is_sign_flip_design(design)) {
    const std::vector<std::uint64_t> words =
        sign_flip_bits(random, options.resamples, design.units());
    const Relabelling* all = design.relabellings.data();
    std::array<std::vector<double>, kLanes> lane_sums;
    for (auto& sums : lane_sums)
      sums.assign(static_cast<std::size_t>(groups), 0.0);
    auto block = [&]<std::size_t Lanes>(std::uint64_t first) {
      sign_flip_block<Lanes>(
          words, first, design.units(), [&](std::size_t lane, std::size_t u, std::size_t bit) {
            lane_sums[lane][static_cast<std::size_t>(units[u].group)] += all[2 * u + bit].intercept;
          });
      for (std::size_t lane = 0; lane < Lanes; ++lane) {
        count += q_of(lane_sums[lane]) >= result.statistic - tol;
        ++total;
        std::fill(lane_sums[lane].begin(), lane_sums[lane].end(), 0.0);
      }
    };
    std::uint64_t b = 0;
    for (; b + kLanes <= options.resamples; b += kLanes)
      block.template operator()<kLanes>(b);
    for (; b < options.resamples; ++b)
      block.template operator()<1>(b);
  } else {
    std::vector<double> sums(static_cast<std::size_t>(groups), 0.0);
    std::size_t u = 0;  // the unit on_unit is called for (units come in order)
    for_each_pattern(
        design, result.exact, options.resamples, random,
        [&](const Relabelling& unit) {
          sums[static_cast<std::size_t>(units[u++].group)] += unit.intercept;
        },
        [&] {
          count += q_of(sums) >= result.statistic - tol;
          ++total;
          std::fill(sums.begin(), sums.end(), 0.0);
          u = 0;
        });
  }
  result.relabellings = total;
  result.p_value = result.exact
                       ? static_cast<double>(count) / static_cast<double>(total)
                       : (1.0 + static_cast<double>(count)) / (static_cast<double>(total) + 1.0);
  return result;
}

}  // namespace preylab::stats
