#pragma once
// The e-values of stats/sequential.hpp at a few fixed shifts, updated unit by unit in O(bets)
// per unit and shift: what a forecast needs when it replays thousands of pseudo sessions
// (analysis/anytime_validation.cpp). Each value equals ShiftSequence's log_e_above/log_e_below
// at the same shift on the same units (tests/stats/shift_tally_test.cpp checks it), because both
// are the same product of bets, kept here as running products of (1 ± λ_j Y).
#include <cstddef>
#include <span>
#include <vector>

namespace preylab::stats {

class ShiftTally {
 public:
  // `shifts`: the shifts whose e-values are kept; `bets`: empty = default_bets().
  explicit ShiftTally(std::vector<double> shifts, std::span<const double> bets = {});

  // One unit (pair differences >= 1, finite; scale > 0): returns false and adds nothing else.
  bool add_unit(std::span<const double> differences, double scale);

  [[nodiscard]] std::size_t shifts() const { return shifts_.size(); }
  [[nodiscard]] double shift(std::size_t i) const { return shifts_[i]; }
  [[nodiscard]] int units() const { return units_; }
  [[nodiscard]] double log_e_above(std::size_t i) const;  // log U(shift i)
  [[nodiscard]] double log_e_below(std::size_t i) const;  // log D(shift i)
  // log((U(shift high) + D(shift low)) / 2): against low <= truth <= high.
  [[nodiscard]] double log_e_outside(std::size_t low, std::size_t high) const;

 private:
  [[nodiscard]] double log_mean_of(const std::vector<double>& mantissa,
                                   const std::vector<int>& exponent, std::size_t shift) const;
  std::vector<double> shifts_;
  std::vector<double> bets_;
  // [shift * bets + bet]: Π (1 + λ Y) and Π (1 − λ Y), each as a mantissa times 2^exponent
  // (renormalised when the mantissa leaves [2^-256, 2^256]): a multiply per unit instead of a
  // log1p, ten times faster, and a log only when a value is read.
  std::vector<double> up_, down_;
  std::vector<int> up_exponent_, down_exponent_;
  int units_ = 0;
};

}  // namespace preylab::stats
