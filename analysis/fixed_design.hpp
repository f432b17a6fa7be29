#pragma once
// The fixed design of `preylab validate --design fixed` (docs/validation.md, "Designs"): a lab N
// fixed in advance and validated once, by the exact exchange tests of stats/exchange.hpp on the
// cells matched between sim and lab (analysis/sim_real_checks.hpp). It yields the same members
// and four-outcome claims as the anytime design (analysis/verdict.hpp), so one verdict rule
// reads both.
//
// Members per scope and metric, in this order: the pooled level (every strategy's cells), each
// strategy's level (the units of stats::ExchangeLevelTest: a cell's lab runs against its sim
// runs), then each pair's effect a − b (a before b in the strategy order; per instance with
// both cells matched, (lab_a − lab_b) − (sim_a − sim_b), tested by sign flips). Claims:
//   inside        — TOST at ±margin, p <= alpha (no multiplicity: intersection–union);
//   beyond        — H0 |δ| <= margin, p = min(1, 2 min(p_greater(+margin), p_less(−margin))),
//                   Holm over the beyond family: every member of every scope and metric, and
//                   every opposite-sign test;
//   differs       — two-sided p at δ = 0, Holm over the differs family (every member);
//   opposite_sign — effects whose sim sign is shown (sign flips of sim's own a − b on every sim
//                   instance of the scope, two-sided at alpha, as the anytime design asks):
//                   H0 "the lab effect on the matched instances has sim's sign", i.e.
//                   δ >= −sim_effect when sim's sign is + (δ <= −sim_effect when −), one-sided,
//                   sim_effect being sim's mean a − b on the matched instances (sim_reference);
//                   it joins the beyond family.
// runs_to_decide, where no claim settles a member yet: the lab runs per cell for an 80 % chance
// of the claim its estimate points to — inside (detail::runs_for_equivalence, as LevelCheck's)
// or, with the estimate beyond the margin, beyond (normal approximation at the Holm step's worst
// case α/m, and at least the cells whose exact sign flips can reach it).
// Intervals are the 95 % exchange-test inversion (unbounded where no two-sided exact test can
// reach 0.05). Every test draws from a seed derived from the user seed and the member's label
// (levels and effects the same labels as check_part's, so their intervals equal LevelCheck's and
// PairEffect's), so nothing depends on the order of scopes or on threads.
#include <optional>
#include <vector>

#include "analysis/sim_real_checks.hpp"
#include "analysis/verdict.hpp"

namespace preylab::analysis {

// One member and the p-values behind its claims.
struct FixedMemberTest {
  MemberEvidence evidence;
  bool exact = true;            // every relabelling enumerated (else Monte Carlo)
  double p_inside = 1.0;        // TOST at ±margin; inside = p_inside <= alpha
  double p_beyond = 1.0;        // H0 |δ| <= margin
  double p_beyond_holm = 1.0;   // Holm over the beyond family; beyond = p_beyond_holm <= alpha
  double p_differs = 1.0;       // two-sided, H0 δ = 0
  double p_differs_holm = 1.0;  // Holm over the differs family; differs = ... <= alpha
  // Effects: sim's own a − b on every sim instance of the scope with both strategies, two-sided
  // sign-flip p at 0, and its sign when that p <= alpha (+1 or −1; 0: not shown, no test).
  double p_sim_sign = 1.0;
  int sim_sign = 0;
  // Effects with sim_sign != 0: H0 "the lab effect has sim's sign", raw and Holm over the
  // beyond family; opposite_sign = *p_opposite_holm <= alpha.
  std::optional<double> p_opposite, p_opposite_holm;
};

struct FixedDesignTests {
  std::vector<FixedMemberTest> members;  // per scope, per metric: levels (pooled first), effects
  int beyond_family = 0;   // hypotheses in the beyond Holm step: members + opposite-sign tests
  int differs_family = 0;  // hypotheses in the differs Holm step: members
};

// The members of every scope with their tests; deterministic for a given seed.
[[nodiscard]] FixedDesignTests fixed_design_tests(const StudyData& data,
                                                  const std::vector<Scope>& scopes,
                                                  const FixedMemberOptions& options);

// The fixed design's members of every scope (fixed_design_tests without the p-values): what
// decide_verdict reads, with interval_name "CI".
[[nodiscard]] std::vector<MemberEvidence> fixed_design_members(const StudyData& data,
                                                               const std::vector<Scope>& scopes,
                                                               const FixedMemberOptions& options);

}  // namespace preylab::analysis
