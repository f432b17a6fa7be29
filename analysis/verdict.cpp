#include "analysis/verdict.hpp"

#include <algorithm>

namespace preylab::analysis {

namespace {
int severity(Verdict verdict) {
  return verdict == Verdict::contradicted ? 2 : verdict == Verdict::inconclusive ? 1 : 0;
}

std::string inconclusive_headline(std::optional<int> runs) {
  return runs ? "inconclusive at this N (need ≈ " + std::to_string(*runs) + " lab runs per cell)"
              : "inconclusive at this N";
}

std::string metric_words(Metric metric) {
  return metric == Metric::captured_prey ? "captured prey" : "efficiency";
}
}  // namespace

std::string to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::not_invalidated:
      return "not invalidated";
    case Verdict::contradicted:
      return "contradicted";
    case Verdict::inconclusive:
      return "inconclusive";
  }
  return "inconclusive";
}

Verdict worst(Verdict a, Verdict b) {
  return severity(a) >= severity(b) ? a : b;
}

VerdictOutcome decide_verdict(const ScopeEvidence& evidence) {
  VerdictOutcome outcome;
  for (const FamilyTest& member : evidence.family) {
    if (member.rejected)
      outcome.reasons.push_back(member.sentence);
  }
  if (!outcome.reasons.empty()) {
    outcome.verdict = Verdict::contradicted;
    outcome.headline = to_string(Verdict::contradicted);
    return outcome;
  }
  bool all_equivalent = !evidence.levels.empty();
  std::optional<int> runs;
  for (const LevelCheck& level : evidence.levels) {
    if (level.equivalent)
      continue;
    all_equivalent = false;
    outcome.reasons.push_back("not yet shown within the margin: " + describe_level(level));
    if (level.runs_for_equivalence)
      runs = std::max(runs.value_or(0), *level.runs_for_equivalence);
  }
  for (const std::string& pair : evidence.opposite_decision_pairs)
    outcome.reasons.push_back("sim and the lab runs take opposite significant decisions on " +
                              pair +
                              " (no check of the family rejects it: read it as chance "
                              "until more runs confirm it)");
  if (all_equivalent && !evidence.opposite_decisions) {
    outcome.verdict = Verdict::not_invalidated;
    outcome.headline = to_string(Verdict::not_invalidated);
    for (const LevelCheck& level : evidence.levels) {
      outcome.reasons.push_back(metric_words(level.metric) + " of " +
                                level.strategy.value_or("all strategies") +
                                " is within its margin: " + describe_level(level));
    }
    outcome.reasons.push_back(
        "no check of levels or strategy effects finds a difference from sim beyond chance");
    return outcome;
  }
  outcome.verdict = Verdict::inconclusive;
  outcome.runs_needed = runs;
  outcome.headline = inconclusive_headline(runs);
  outcome.reasons.push_back(
      "no check of levels or strategy effects finds a difference from sim beyond chance, but "
      "the runs are too few to show agreement");
  return outcome;
}

VerdictOutcome overall_verdict(const std::vector<VerdictOutcome>& scopes,
                               const std::vector<std::string>& scope_names) {
  VerdictOutcome overall;
  if (scopes.empty()) {
    overall.verdict = Verdict::inconclusive;
    overall.headline = to_string(Verdict::inconclusive);
    overall.reasons.push_back("the study holds no valid real runs: nothing to validate against");
    return overall;
  }
  overall.verdict = Verdict::not_invalidated;
  for (std::size_t i = 0; i < scopes.size(); ++i) {
    overall.verdict = worst(overall.verdict, scopes[i].verdict);
    if (scopes[i].verdict == Verdict::inconclusive && scopes[i].runs_needed)
      overall.runs_needed = std::max(overall.runs_needed.value_or(0), *scopes[i].runs_needed);
    overall.reasons.push_back((i < scope_names.size() ? scope_names[i] : std::string("?")) + ": " +
                              scopes[i].headline);
  }
  if (overall.verdict != Verdict::inconclusive)
    overall.runs_needed.reset();
  overall.headline = overall.verdict == Verdict::inconclusive
                         ? inconclusive_headline(overall.runs_needed)
                         : to_string(overall.verdict);
  return overall;
}

}  // namespace preylab::analysis
