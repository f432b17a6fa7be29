#pragma once
// Anytime-valid inference on a location shift between two sources (lab vs sim on matched
// cells), for validation that is re-run after every lab session (docs/validation.md, "Anytime
// design"). Everything here holds uniformly over looks: however often and whenever a user looks,
// and whether they stop because of what they saw, a confidence sequence misses the truth at some
// look with probability at most alpha, and an e-process crosses 1/alpha under its null at some
// look with probability at most alpha (Ville's inequality).
//
// The model. A *unit* is one matched cell (or one block of cells) observed once: a set of pair
// differences x_k = lab − sim (each pair a lab run and a sim run of the same cell, no run in two
// units). Under H0(shift) — lab = sim + shift in distribution on every cell (exchangeable source
// labels after the shift) — each x_k − shift is symmetric about 0, so
//     Y(shift) = mean_k clip((x_k − shift) / scale, −1, 1)
// has mean 0 given everything before it, and lies in [−1, 1]. Betting a fraction λ of one's
// wealth on Y at each unit, W = Π_i (1 + λ Y_i), is then a nonnegative martingale (testing by
// betting: Waudby-Smith & Ramdas 2024, JRSS-B; Shafer 2021). A fixed grid of bets λ_j, mixed with
// equal weights, gives
//     U(shift) = mean_j Π_i (1 + λ_j Y_i(shift))   (evidence that the truth is above `shift`)
//     D(shift) = mean_j Π_i (1 − λ_j Y_i(shift))   (evidence that the truth is below `shift`)
// Both are e-processes; a product does not depend on the order of the units inside a look, and
// since Y_i is nonincreasing in the shift, U is nonincreasing and D nondecreasing, so the
// confidence sequence {shift : U < 2/alpha and D < 2/alpha} is an interval found by a bracketing
// root search.
// The scale is fixed before the lab data are seen (from sim's runs): it only sets how
// magnitudes of x are used, never the validity. At the extremes every Y is ±1 and U is at most
// mean_j (1 + λ_j)^n < 2^n: with 5 units and the default grid that is 4.84, far below the
// 2/0.05 = 40 either side needs at alpha = 0.05 (no grid can exceed 2^5 = 32), so short sequences
// are unbounded — honestly. The default grid first reaches 40 at 9 units (41.4): from then on,
// at alpha = 0.05, both ends are finite whatever the data.
//
// Written here because no Debian-packaged C++ library offers betting confidence sequences; the
// method follows the published papers (and the public confseq library's documentation) only.
#include <cstddef>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace preylab::stats {

// The default grid of bets: 0.95 · 2^(−j/2), j = 0..13 (0.95 down to ≈ 0.011), equal weights.
[[nodiscard]] std::span<const double> default_bets();

class ShiftSequence {
 public:
  // Bets outside (0, 1) (or not finite) are dropped; none left (or empty): default_bets().
  explicit ShiftSequence(std::vector<double> bets = {});

  // Adds one unit: its pair differences (>= 1, finite) and its scale (> 0, finite), in the unit
  // of the differences. Returns false (and adds nothing) for invalid input.
  bool add_unit(std::span<const double> differences, double scale);

  [[nodiscard]] int units() const { return static_cast<int>(units_.size()); }
  // Mean over units of the unit's mean difference (the point estimate of the shift); NaN when
  // there is no unit.
  [[nodiscard]] double estimate() const;

  // Natural logarithms of the e-values at the current look (0 with no unit: e = 1).
  [[nodiscard]] double log_e_above(double shift) const;  // log U(shift)
  [[nodiscard]] double log_e_below(double shift) const;  // log D(shift)
  // Against H0: low <= truth <= high: log((U(high) + D(low)) / 2). With low = high = shift, the
  // two-sided test of truth = shift.
  [[nodiscard]] double log_e_outside(double low, double high) const;
  [[nodiscard]] double log_e_differs(double shift) const { return log_e_outside(shift, shift); }

  // The confidence set at the current look: {shift : U(shift) < 2/alpha and D(shift) < 2/alpha};
  // an end is ±infinity when no finite shift is excluded on that side. Ends to 1e-10 relative to
  // the largest unit scale (a bracketing root search, TOMS 748), each returned end on the
  // excluded side (log U(low) >= log(2/alpha), log D(high) >= log(2/alpha)), so [low, high]
  // contains the set. No unit: (−inf, +inf); alpha outside (0, 1): both ends NaN. One look's set
  // is never empty (U >= c and D >= c at one shift, c > 1, would need Σ_i Y_i > 0 and < 0, since
  // log(1 + x) <= x), so low < high; only the running intersection can be empty.
  [[nodiscard]] std::pair<double, double> confidence_interval(double alpha) const;

 private:
  struct Unit {
    std::size_t begin = 0, end = 0;  // range in differences_
    double scale = 1.0;
  };
  [[nodiscard]] double log_mixture(double shift, double sign) const;
  std::vector<double> bets_;
  std::vector<double> differences_;
  std::vector<Unit> units_;
};

// A confidence sequence over looks: the running intersection of each look's confidence set, so
// it only narrows (still covering the truth at every look with probability >= 1 − alpha, since
// each set does simultaneously). An empty intersection (low > high) means the data are not a
// location shift of sim at all; callers report it.
struct RunningInterval {
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  void intersect(std::pair<double, double> interval);
  [[nodiscard]] bool empty() const { return low > high; }
};

// e-Holm (closed testing with the arithmetic mean of e-values, Vovk & Wang 2021, Ann. Statist.):
// hypothesis j is rejected at alpha when, for every subset I containing j, mean_{i in I} e_i >=
// 1/alpha. Returns each hypothesis's adjusted log e-value, min over those subsets of
// log(mean_I e): reject j iff it is >= log(1/alpha). Valid under any dependence between the
// e-values; applied at every look, the hypotheses rejected at any look are together wrong with
// probability at most alpha (each intersection's mean is itself an e-process, when the e-processes
// are adapted to the same looks, as ones updated from the same lab sessions are). It dominates
// e-Bonferroni (reject when e_j >= K/alpha). Input and output in natural logs; ±infinity allowed
// (−infinity: e = 0). A NaN input gets NaN and counts as e = 0 in the others' subsets.
// O(K log K).
[[nodiscard]] std::vector<double> e_holm_adjusted(std::span<const double> log_e);

}  // namespace preylab::stats
