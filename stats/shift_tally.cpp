#include "stats/shift_tally.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stats/sequential.hpp"

namespace preylab::stats {

namespace {
// log(mean_j exp(v_j)) without overflow.
double log_mean_exp(const double* values, std::size_t n) {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < n; ++j)
    top = std::max(top, values[j]);
  if (!std::isfinite(top))
    return top;
  double sum = 0.0;
  for (std::size_t j = 0; j < n; ++j)
    sum += std::exp(values[j] - top);
  return top + std::log(sum / static_cast<double>(n));
}
// Keeps mantissa in [2^-256, 2^256] by moving powers of two into the exponent (exact).
void renormalise(double& mantissa, int& exponent) {
  if (mantissa > 0x1p256 || (mantissa < 0x1p-256 && mantissa > 0.0)) {
    int e = 0;
    mantissa = std::frexp(mantissa, &e);
    exponent += e;
  }
}
}  // namespace

ShiftTally::ShiftTally(std::vector<double> shifts, std::span<const double> bets)
    : shifts_(std::move(shifts)) {
  const std::span<const double> grid = bets.empty() ? default_bets() : bets;
  bets_.assign(grid.begin(), grid.end());
  up_.assign(shifts_.size() * bets_.size(), 1.0);
  down_.assign(shifts_.size() * bets_.size(), 1.0);
  up_exponent_.assign(up_.size(), 0);
  down_exponent_.assign(down_.size(), 0);
}

bool ShiftTally::add_unit(std::span<const double> differences, double scale) {
  if (differences.empty() || !(scale > 0.0) || !std::isfinite(scale))
    return false;
  for (double x : differences) {
    if (!std::isfinite(x))
      return false;
  }
  const std::size_t bets = bets_.size();
  for (std::size_t s = 0; s < shifts_.size(); ++s) {
    double y = 0.0;
    for (double x : differences)
      y += std::clamp((x - shifts_[s]) / scale, -1.0, 1.0);
    y /= static_cast<double>(differences.size());
    for (std::size_t j = 0; j < bets; ++j) {
      const std::size_t k = s * bets + j;
      up_[k] *= 1.0 + bets_[j] * y;
      down_[k] *= 1.0 - bets_[j] * y;
      renormalise(up_[k], up_exponent_[k]);
      renormalise(down_[k], down_exponent_[k]);
    }
  }
  ++units_;
  return true;
}

double ShiftTally::log_e_above(std::size_t i) const {
  return log_mean_of(up_, up_exponent_, i);
}

double ShiftTally::log_e_below(std::size_t i) const {
  return log_mean_of(down_, down_exponent_, i);
}

double ShiftTally::log_mean_of(const std::vector<double>& mantissa,
                               const std::vector<int>& exponent, std::size_t shift) const {
  const std::size_t bets = bets_.size();
  std::vector<double> logs(bets);
  for (std::size_t j = 0; j < bets; ++j) {
    const std::size_t k = shift * bets + j;
    logs[j] = mantissa[k] > 0.0 ? std::log(mantissa[k]) + exponent[k] * std::log(2.0)
                                : -std::numeric_limits<double>::infinity();
  }
  return log_mean_exp(logs.data(), bets);
}

double ShiftTally::log_e_outside(std::size_t low, std::size_t high) const {
  const double a = log_e_above(high), b = log_e_below(low);
  const double top = std::max(a, b);
  if (!std::isfinite(top))
    return top;
  return top + std::log((std::exp(a - top) + std::exp(b - top)) / 2.0);
}

}  // namespace preylab::stats
