#pragma once
// The verdict rule (docs/validation.md, "Verdicts"), one pure function of the evidence of one
// scope, shared by both designs (anytime sequences and fixed-N exact tests), so it can be tested
// on its own.
//
// Every member of a scope — a level (one strategy's, or all strategies' pooled, lab − sim on
// the same instances) or a strategy effect (the lab's a − b minus sim's a − b) on one metric —
// has an interval and a margin ±Δ, and ends in one of four outcomes (Lakens, Scheel & Isager
// 2018: a difference test and an equivalence test together):
//   equivalent                — interval inside ±Δ, 0 not excluded: agreement;
//   equivalent, with a bias   — interval inside ±Δ, 0 excluded: agreement, the bias named;
//   differs, size not known   — 0 excluded (the family's multiplicity), not inside, not beyond;
//   beyond the margin         — |δ| <= Δ rejected (the family's multiplicity);
// or it is still undecided. The scope's verdict:
//   contradicted     — a member is beyond its margin, or a strategy effect is shown of the
//                      opposite sign to an effect sim itself shows;
//   not invalidated  — not contradicted, and every level (each strategy's and the pooled one,
//                      every metric) is shown inside its margin (intersection–union: each at
//                      alpha, no multiplicity needed);
//   inconclusive     — otherwise, with the lab runs per cell that would decide.
#include <optional>
#include <string>
#include <vector>

#include "analysis/sim_real_checks.hpp"

namespace preylab::analysis {

enum class Verdict { not_invalidated, contradicted, inconclusive };
[[nodiscard]] std::string to_string(Verdict verdict);  // "not invalidated", ...
// contradicted > inconclusive > not invalidated.
[[nodiscard]] Verdict worst(Verdict a, Verdict b);

enum class MemberKind { level, effect };
[[nodiscard]] std::string to_string(MemberKind kind);  // "level", "effect"

enum class Claim { undecided, equivalent, equivalent_with_bias, differs, beyond_margin };
[[nodiscard]] std::string to_string(Claim claim);  // "undecided", "equivalent", ...

// One member of a scope's family, as either design measured it.
struct MemberEvidence {
  std::string scope;  // setup key or "all"
  Metric metric = Metric::efficiency;
  MemberKind kind = MemberKind::level;
  std::optional<core::StrategyId> strategy;  // level: nullopt = all strategies pooled
  core::StrategyId a, b;                     // effect: a − b (a before b in the strategy order)
  std::string noun = "lab robots";           // real_runs_noun(): "emulated robots", ...
  int cells = 0;          // matched cells (level) or instances with both strategies (effect)
  double estimate = 0.0;  // lab − sim (level) or lab effect − sim effect, the metric's unit
  double low = -kUnbounded, high = kUnbounded;  // 95 % interval (confidence sequence or CI)
  double margin = 0.0;                          // ±Δ, absolute, the metric's unit
  Margin margin_rule;                           // as given (relative to sim_reference, or absolute)
  double sim_reference = 0.0;         // sim's mean (level) or sim's effect a − b (effect)
  bool inside = false;                // interval inside (−Δ, Δ) at alpha
  bool differs = false;               // 0 rejected, with the family's multiplicity
  bool beyond = false;                // |δ| <= Δ rejected, with the family's multiplicity
  bool opposite_sign = false;         // effect: lab's a − b shown of the opposite sign to sim's
  std::optional<int> runs_to_decide;  // lab runs per cell for an 80 % chance of a claim
};

[[nodiscard]] Claim claim_of(const MemberEvidence& member);
// Plain words, e.g. "emulated robots are 4.6 % less efficient than sim (labella, 4x0.01),
// within the ±10 % margin (95 % CS −8.1 % to −1.2 %)".
[[nodiscard]] std::string describe_member(const MemberEvidence& member,
                                          const std::string& interval_name = "CS");
// "labella", "all strategies" or "alliance − li".
[[nodiscard]] std::string member_label(const MemberEvidence& member);

struct ScopeEvidence {
  std::string scope;
  std::vector<MemberEvidence> members;  // levels (pooled first), then effects, per metric
  std::string interval_name = "CS";     // "CS" (anytime) or "CI" (fixed)
  // Lab runs per cell for an 80 % chance that the verdict is conclusive; nullopt when unknown
  // or beyond what the forecast tries.
  std::optional<int> runs_needed;
  int runs_now = 0;  // lab runs per cell now (for "need ≈ n" wording)
  // The most lab runs per cell the forecast tried when runs_needed is nullopt ("need more
  // than 80"); 0 when no forecast ran.
  int runs_beyond = 0;
};

struct VerdictOutcome {
  Verdict verdict = Verdict::inconclusive;
  std::optional<int> runs_needed;    // inconclusive: lab runs per cell that would decide
  int runs_beyond = 0;               // inconclusive, runs_needed unknown: "more than" this many
  std::string headline;              // "contradicted", "inconclusive at this N (need ≈ 12 …)"
  std::vector<std::string> reasons;  // plain words, the deciding ones first
};

[[nodiscard]] VerdictOutcome decide_verdict(const ScopeEvidence& evidence);

// The overall verdict: the worst scope; runs_needed the largest of the inconclusive scopes.
[[nodiscard]] VerdictOutcome overall_verdict(const std::vector<VerdictOutcome>& scopes,
                                             const std::vector<std::string>& scope_names);

}  // namespace preylab::analysis
