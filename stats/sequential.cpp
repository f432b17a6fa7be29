#include "stats/sequential.hpp"

#include <boost/math/policies/policy.hpp>
#include <boost/math/tools/toms748_solve.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>

namespace preylab::stats {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Each bet's product over the units is kept as mantissa · 2^exponent: every kBlock units the
// binary exponent is moved into an integer (exact). A factor 1 ± λY lies in [1 − λ, 1 + λ] ⊂
// [2^−53, 2) for a bet λ in (0, 1), so a product of 16 factors times a mantissa in [1/2, 1) stays
// a normal number within [2^−849, 2^16]. No logarithm per unit or per bet (one log1p per unit
// and bet costs ten times as much), one per evaluation; the rounding is a relative 1e-16 per
// factor, and every step is monotone in the shift, so the computed U stays nonincreasing and D
// nondecreasing.
constexpr int kBlock = 16;
// Bets processed together in local arrays; more bets take several passes over the units.
constexpr std::size_t kChunk = 32;

// Splits a positive normal double into its mantissa in [1/2, 1) (returned in place) and adds
// its binary exponent to `exponent`.
inline void split_exponent(double& value, long& exponent) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  exponent += static_cast<long>((bits >> 52) & 0x7ffU) - 1022;
  value = std::bit_cast<double>((bits & 0x800f'ffff'ffff'ffffULL) | 0x3fe0'0000'0000'0000ULL);
}

// 2^e for e <= 0; 0 below the normal range.
inline double power_of_two(long e) {
  return e < -1022 ? 0.0 : std::bit_cast<double>(static_cast<std::uint64_t>(e + 1023) << 52);
}

bool valid_bet(double bet) {
  return std::isfinite(bet) && bet > 0.0 && bet < 1.0;
}

// log(exp(a) + exp(b)), exact at ±infinity.
double log_add(double a, double b) {
  if (a < b)
    std::swap(a, b);
  if (b == -kInf || a == kInf)
    return a;
  return a + std::log1p(std::exp(b - a));
}
}  // namespace

std::span<const double> default_bets() {
  static const std::array<double, 14> bets = [] {
    std::array<double, 14> out{};
    for (std::size_t j = 0; j < out.size(); ++j)
      out[j] = 0.95 * std::exp2(-0.5 * static_cast<double>(j));
    return out;
  }();
  return bets;
}

ShiftSequence::ShiftSequence(std::vector<double> bets) {
  std::erase_if(bets, [](double bet) { return !valid_bet(bet); });
  if (bets.empty()) {
    const auto fallback = default_bets();
    bets.assign(fallback.begin(), fallback.end());
  }
  bets_ = std::move(bets);
}

bool ShiftSequence::add_unit(std::span<const double> differences, double scale) {
  if (differences.empty() || !std::isfinite(scale) || scale <= 0.0)
    return false;
  if (!std::all_of(differences.begin(), differences.end(),
                   [](double x) { return std::isfinite(x); }))
    return false;
  const std::size_t begin = differences_.size();
  differences_.insert(differences_.end(), differences.begin(), differences.end());
  units_.push_back({begin, differences_.size(), scale});
  return true;
}

double ShiftSequence::estimate() const {
  if (units_.empty())
    return kNaN;
  double sum = 0.0;
  for (const Unit& unit : units_) {
    double unit_sum = 0.0;
    for (std::size_t k = unit.begin; k < unit.end; ++k)
      unit_sum += differences_[k];
    sum += unit_sum / static_cast<double>(unit.end - unit.begin);
  }
  return sum / static_cast<double>(units_.size());
}

// log mean_j Π_i (1 + sign · λ_j · Y_i(shift)), each product kept as mantissa · 2^exponent.
double ShiftSequence::log_mixture(double shift, double sign) const {
  if (units_.empty())
    return 0.0;
  const std::size_t bets = bets_.size();
  std::vector<double> all_mantissas;  // only with more than kChunk bets
  std::vector<long> all_exponents;
  std::array<double, kChunk> product{};
  std::array<long, kChunk> exponent{};
  for (std::size_t first = 0; first < bets; first += kChunk) {
    const std::size_t size = std::min(kChunk, bets - first);
    std::array<double, kChunk> bet{};
    for (std::size_t j = 0; j < size; ++j) {
      bet[j] = sign * bets_[first + j];
      product[j] = 1.0;
      exponent[j] = 0;
    }
    int in_block = 0;
    for (const Unit& unit : units_) {
      double y = 0.0;
      for (std::size_t k = unit.begin; k < unit.end; ++k)
        y += std::clamp((differences_[k] - shift) / unit.scale, -1.0, 1.0);
      y /= static_cast<double>(unit.end - unit.begin);
      for (std::size_t j = 0; j < size; ++j)
        product[j] *= 1.0 + bet[j] * y;
      if (++in_block == kBlock) {
        for (std::size_t j = 0; j < size; ++j)
          split_exponent(product[j], exponent[j]);
        in_block = 0;
      }
    }
    for (std::size_t j = 0; j < size; ++j)
      split_exponent(product[j], exponent[j]);
    if (bets > kChunk) {
      all_mantissas.insert(all_mantissas.end(), product.begin(), product.begin() + size);
      all_exponents.insert(all_exponents.end(), exponent.begin(), exponent.begin() + size);
    }
  }
  const double* mantissa = bets > kChunk ? all_mantissas.data() : product.data();
  const long* exponents = bets > kChunk ? all_exponents.data() : exponent.data();
  const long largest = *std::max_element(exponents, exponents + bets);
  double total = 0.0;  // Σ_j m_j 2^(e_j − largest), in [1/2, #bets)
  for (std::size_t j = 0; j < bets; ++j)
    total += mantissa[j] * power_of_two(exponents[j] - largest);
  return std::log(total / static_cast<double>(bets)) +
         static_cast<double>(largest) * std::numbers::ln2;
}

double ShiftSequence::log_e_above(double shift) const {
  return log_mixture(shift, 1.0);
}
double ShiftSequence::log_e_below(double shift) const {
  return log_mixture(shift, -1.0);
}

double ShiftSequence::log_e_outside(double low, double high) const {
  return log_add(log_mixture(high, 1.0), log_mixture(low, -1.0)) - std::log(2.0);
}

std::pair<double, double> ShiftSequence::confidence_interval(double alpha) const {
  if (!(alpha > 0.0 && alpha < 1.0))
    return {kNaN, kNaN};
  if (units_.empty())
    return {-kInf, kInf};
  const double threshold = std::log(2.0 / alpha);
  const auto [min_it, max_it] = std::minmax_element(differences_.begin(), differences_.end());
  const double min_x = *min_it, max_x = *max_it;
  double max_scale = 0.0;
  for (const Unit& unit : units_)
    max_scale = std::max(max_scale, unit.scale);

  // A shift at which every Y is +1 and one at which every Y is −1, checked in the same floating
  // point operations log_mixture uses (they are monotone, so the extreme difference and the
  // largest scale decide). U is nonincreasing and D nondecreasing, so U(all_above) = sup U and
  // D(all_below) = sup D, both mean_j (1 + λ_j)^n computed factor for factor alike, and
  // U(all_below) = D(all_above) = mean_j (1 − λ_j)^n < 1 < 2/alpha: two evaluations bracket both
  // ends.
  double step = max_scale;
  double all_above = min_x - step;
  while ((min_x - all_above) / max_scale < 1.0 && std::isfinite(all_above)) {
    step *= 2.0;
    all_above = min_x - step;
  }
  step = max_scale;
  double all_below = max_x + step;
  while ((max_x - all_below) / max_scale > -1.0 && std::isfinite(all_below)) {
    step *= 2.0;
    all_below = max_x + step;
  }
  if (!std::isfinite(all_above) || !std::isfinite(all_below))
    return {-kInf, kInf};  // differences near the largest double: nothing to bracket
  const double f_sup = log_mixture(all_above, 1.0) - threshold;
  if (f_sup < 0.0)
    return {-kInf, kInf};  // too few units to exclude any shift on either side
  const double f_inf = log_mixture(all_above, -1.0) - threshold;

  const double tolerance = 1e-10 * max_scale;
  const auto close_enough = [tolerance](double a, double b) {
    const double width = std::abs(b - a);
    return width <= tolerance || width <= 4.0 * std::numeric_limits<double>::epsilon() *
                                              std::max(std::abs(a), std::abs(b));
  };
  using Policy = boost::math::policies::policy<
      boost::math::policies::domain_error<boost::math::policies::ignore_error>,
      boost::math::policies::evaluation_error<boost::math::policies::ignore_error>>;

  // Lower end: sup{shift : log U(shift) >= threshold}, U nonincreasing from f_sup >= 0 at
  // all_above to f_inf < 0 at all_below. The returned end has log U >= threshold (excluded).
  const auto above = [&](double shift) { return log_mixture(shift, 1.0) - threshold; };
  std::uintmax_t iterations = 200;
  const double low = boost::math::tools::toms748_solve(above, all_above, all_below, f_sup, f_inf,
                                                       close_enough, iterations, Policy{})
                         .first;
  // Upper end: inf{shift : log D(shift) >= threshold}, D nondecreasing, symmetric.
  const auto below = [&](double shift) { return log_mixture(shift, -1.0) - threshold; };
  iterations = 200;
  const double high = boost::math::tools::toms748_solve(below, all_above, all_below, f_inf, f_sup,
                                                        close_enough, iterations, Policy{})
                          .second;
  return {low, high};
}

void RunningInterval::intersect(std::pair<double, double> interval) {
  low = std::max(low, interval.first);
  high = std::min(high, interval.second);
}

std::vector<double> e_holm_adjusted(std::span<const double> log_e) {
  const std::size_t count = log_e.size();
  std::vector<double> adjusted(count, kNaN);
  if (count == 0)
    return adjusted;
  // NaN counts as e = 0 in the other hypotheses' intersections (the conservative reading).
  std::vector<double> value(log_e.begin(), log_e.end());
  for (double& v : value)
    if (std::isnan(v))
      v = -kInf;
  std::vector<std::size_t> order(count);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return value[a] < value[b]; });
  std::vector<double> sorted(count);
  for (std::size_t r = 0; r < count; ++r)
    sorted[r] = value[order[r]];
  // prefix[m] = log of the sum of the m smallest e-values.
  std::vector<double> prefix(count + 1, -kInf);
  for (std::size_t m = 0; m < count; ++m)
    prefix[m + 1] = log_add(prefix[m], sorted[m]);

  // For the hypothesis of rank r, the intersection of it and the m smallest others has
  // log-sum log_add(sorted[r], prefix[m]) for m <= r, and prefix[m + 1] for m >= r. Its mean
  // over m first falls and then rises (adding a value below the mean lowers it, and the next
  // value is larger still), and the m where it stops falling never decreases with r (a larger
  // e_r raises every mean and leaves smaller others): one pass over r and m.
  const auto log_mean = [&](std::size_t r, std::size_t m) {
    const double log_sum = m <= r ? log_add(sorted[r], prefix[m]) : prefix[m + 1];
    return log_sum - std::log(static_cast<double>(m + 1));
  };
  std::size_t m = 0;
  for (std::size_t r = 0; r < count; ++r) {
    double current = log_mean(r, m);
    while (m + 1 < count) {
      const double next = log_mean(r, m + 1);
      if (!(next < current))
        break;
      current = next;
      ++m;
    }
    adjusted[order[r]] = current;
  }
  for (std::size_t j = 0; j < count; ++j)
    if (std::isnan(log_e[j]))
      adjusted[j] = kNaN;
  return adjusted;
}

}  // namespace preylab::stats
