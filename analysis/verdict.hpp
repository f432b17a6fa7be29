#pragma once
// The verdict rule (docs/validation.md, "Verdicts"), a pure function of the evidence of one
// scope, so it can be tested on its own:
//   contradicted     — a member of the scope's family (level or effects, any metric) is
//                      rejected after Holm over the whole family;
//   not invalidated  — nothing is rejected AND there is positive evidence: every strategy's
//                      level on every metric is equivalent within its margin (TOST), and no pair
//                      has opposite significant decisions in sim and real;
//   inconclusive     — otherwise, with the real runs per cell that would decide.
#include <optional>
#include <string>
#include <vector>

#include "analysis/sim_real_checks.hpp"

namespace preylab::analysis {

enum class Verdict { not_invalidated, contradicted, inconclusive };
[[nodiscard]] std::string to_string(Verdict verdict);  // "not invalidated", ...
// contradicted > inconclusive > not invalidated.
[[nodiscard]] Verdict worst(Verdict a, Verdict b);

struct ScopeEvidence {
  std::string scope;
  std::vector<FamilyTest> family;   // this scope's members (after the family-wide Holm)
  std::vector<LevelCheck> levels;   // per strategy × metric rows (not the pooled ones)
  bool opposite_decisions = false;  // a pair with opposite significant sim and real decisions
  std::vector<std::string> opposite_decision_pairs;  // "efficiency, alliance vs li"
  // Real runs per cell for 80 % power to reproduce the sim decisions the real runs do not
  // reproduce yet (the power search); nullopt when none is pending or none reachable. Reported
  // beside the verdict; it does not set the verdict's N, since reproducing every decision is
  // not what "not invalidated" asks (a small sim effect may need far more runs than agreement).
  std::optional<int> runs_for_decisions;
};

struct VerdictOutcome {
  Verdict verdict = Verdict::inconclusive;
  std::optional<int> runs_needed;    // inconclusive: real runs per cell that would decide
  std::string headline;              // "contradicted", "inconclusive at this N (need ≈ 12)"
  std::vector<std::string> reasons;  // plain words, the deciding ones first
};

[[nodiscard]] VerdictOutcome decide_verdict(const ScopeEvidence& evidence);

// The overall verdict: the worst scope; runs_needed the largest of the inconclusive scopes.
[[nodiscard]] VerdictOutcome overall_verdict(const std::vector<VerdictOutcome>& scopes,
                                             const std::vector<std::string>& scope_names);

}  // namespace preylab::analysis
