#include "analysis/verdict.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/text.hpp"

namespace preylab::analysis {

namespace {
int severity(Verdict verdict) {
  return verdict == Verdict::contradicted ? 2 : verdict == Verdict::inconclusive ? 1 : 0;
}

std::string inconclusive_headline(std::optional<int> runs, int beyond = 0) {
  if (runs)
    return "inconclusive at this N (need ≈ " + std::to_string(*runs) + " lab runs per cell)";
  if (beyond > 0)
    return "inconclusive at this N (need more than " + std::to_string(beyond) +
           " lab runs per cell)";
  return "inconclusive at this N";
}

std::string metric_words(Metric metric) {
  return metric == Metric::captured_prey ? "captured prey" : "efficiency";
}

std::string unit_words(Metric metric) {
  return metric == Metric::captured_prey ? "prey per run" : "prey per duty hour";
}

// A number for people: 3 significant digits, a real minus sign, ∞ for unbounded ends.
std::string people(double value) {
  return core::people_number(value, 3);
}

// An amount in the member's terms: percent of sim's reference when the margin is relative,
// else the metric's unit.
bool in_percent(const MemberEvidence& m) {
  // Effects always in the metric's unit: their relative rule is of the pair's mean level, not of
  // sim's effect (sim_reference), so a percentage of the effect would mislead.
  return m.kind == MemberKind::level && m.margin_rule.relative && std::abs(m.sim_reference) > 0.0 &&
         std::isfinite(m.sim_reference);
}
std::string amount(const MemberEvidence& m, double value) {
  if (in_percent(m))
    return people(100.0 * value / std::abs(m.sim_reference)) + " %";
  return people(value) + " " + unit_words(m.metric);
}
std::string interval(const MemberEvidence& m, const std::string& name) {
  if (std::isinf(m.low) && std::isinf(m.high))
    return "95 % " + name + " unbounded at " + std::to_string(m.cells) +
           (m.kind == MemberKind::level ? " cells" : " instances");
  if (in_percent(m)) {
    const double ref = std::abs(m.sim_reference);
    return "95 % " + name + " " + people(100.0 * m.low / ref) + " % to " +
           people(100.0 * m.high / ref) + " %";
  }
  return "95 % " + name + " " + people(m.low) + " to " + people(m.high);
}
std::string margin_words(const MemberEvidence& m) {
  if (in_percent(m))
    return "±" + people(100.0 * m.margin_rule.value) + " %";
  return "±" + people(m.margin) + " " + unit_words(m.metric);
}

// "emulated robots are 4.6 % less efficient than sim" / "... capture 2.1 prey per run more".
std::string shift_phrase(const MemberEvidence& m) {
  const double d = m.estimate;
  const std::string size = amount(m, std::abs(d));
  if (m.kind == MemberKind::effect) {
    return "the lab's " + m.a + " − " + m.b + " in " + metric_words(m.metric) + " is " + size +
           (d < 0 ? " smaller" : " larger") + " than sim's (" + people(m.sim_reference + d) +
           " vs " + people(m.sim_reference) + " " + unit_words(m.metric) + ")";
  }
  if (m.metric == Metric::efficiency)
    return m.noun + " are " + size + (d < 0 ? " less" : " more") + " efficient than sim";
  return m.noun + " capture " + size + (d < 0 ? " fewer" : " more") + " prey than sim";
}

std::string where(const MemberEvidence& m) {
  return " (" + (m.kind == MemberKind::level ? member_label(m) + ", " : std::string()) + m.scope +
         ")";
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

std::string to_string(MemberKind kind) {
  return kind == MemberKind::level ? "level" : "effect";
}

std::string to_string(Claim claim) {
  switch (claim) {
    case Claim::undecided:
      return "undecided";
    case Claim::equivalent:
      return "equivalent";
    case Claim::equivalent_with_bias:
      return "equivalent with a bias";
    case Claim::differs:
      return "differs, size not yet known";
    case Claim::beyond_margin:
      return "beyond the margin";
  }
  return "undecided";
}

Claim claim_of(const MemberEvidence& member) {
  if (member.beyond || member.opposite_sign)
    return Claim::beyond_margin;
  if (member.inside)
    return member.differs ? Claim::equivalent_with_bias : Claim::equivalent;
  if (member.differs)
    return Claim::differs;
  return Claim::undecided;
}

std::string member_label(const MemberEvidence& member) {
  if (member.kind == MemberKind::effect)
    return member.a + " − " + member.b;
  return member.strategy.value_or("all strategies");
}

std::string describe_member(const MemberEvidence& m, const std::string& interval_name) {
  const std::string span = interval(m, interval_name);
  switch (claim_of(m)) {
    case Claim::beyond_margin:
      if (m.opposite_sign && !m.beyond)
        return "the lab's " + m.a + " − " + m.b + " in " + metric_words(m.metric) +
               " has the opposite sign to sim's (" + people(m.sim_reference + m.estimate) + " vs " +
               people(m.sim_reference) + " " + unit_words(m.metric) + ", " + m.scope + "; " + span +
               " of the difference)";
      return shift_phrase(m) + where(m) + ", beyond the " + margin_words(m) + " margin (" + span +
             ")";
    case Claim::equivalent_with_bias:
      return shift_phrase(m) + where(m) + ", within the " + margin_words(m) + " margin (" + span +
             ")";
    case Claim::equivalent:
      return metric_words(m.metric) + " of " + member_label(m) + " (" + m.scope +
             ") is within the " + margin_words(m) + " margin of sim's (" + span + ")";
    case Claim::differs: {
      std::string text = shift_phrase(m) + where(m) + "; whether that is within the " +
                         margin_words(m) + " margin is not yet known (" + span + ")";
      if (m.runs_to_decide)
        text += "; ≈ " + std::to_string(*m.runs_to_decide) + " lab runs per cell would tell";
      return text;
    }
    case Claim::undecided:
      break;
  }
  return metric_words(m.metric) + " of " + member_label(m) + " (" + m.scope +
         ") not yet shown within the " + margin_words(m) + " margin (estimate " +
         amount(m, m.estimate) + ", " + span + ")";
}

VerdictOutcome decide_verdict(const ScopeEvidence& evidence) {
  VerdictOutcome outcome;
  for (const MemberEvidence& m : evidence.members) {
    if (claim_of(m) == Claim::beyond_margin)
      outcome.reasons.push_back(describe_member(m, evidence.interval_name));
  }
  if (!outcome.reasons.empty()) {
    outcome.verdict = Verdict::contradicted;
    outcome.headline = to_string(Verdict::contradicted);
    return outcome;
  }
  int levels = 0, inside = 0;
  std::vector<std::string> pending, agreeing, biased;
  for (const MemberEvidence& m : evidence.members) {
    if (m.kind != MemberKind::level)
      continue;
    ++levels;
    const Claim claim = claim_of(m);
    if (claim == Claim::equivalent || claim == Claim::equivalent_with_bias) {
      ++inside;
      (claim == Claim::equivalent_with_bias ? biased : agreeing)
          .push_back(describe_member(m, evidence.interval_name));
    } else {
      pending.push_back(describe_member(m, evidence.interval_name));
    }
  }
  if (levels > 0 && inside == levels) {
    outcome.verdict = Verdict::not_invalidated;
    outcome.headline = to_string(Verdict::not_invalidated);
    outcome.reasons.push_back("every level (" + std::to_string(levels) +
                              ", each strategy and all pooled, both metrics) is shown within "
                              "its margin, and no level or strategy effect beyond it");
    for (std::string& text : biased)  // the biases first: what a reader must know
      outcome.reasons.push_back(std::move(text));
    return outcome;
  }
  outcome.verdict = Verdict::inconclusive;
  outcome.runs_needed = evidence.runs_needed;
  outcome.runs_beyond = evidence.runs_needed ? 0 : evidence.runs_beyond;
  outcome.headline = inconclusive_headline(evidence.runs_needed, outcome.runs_beyond);
  outcome.reasons.push_back(std::to_string(inside) + " of " + std::to_string(levels) +
                            " levels shown within their margins; none beyond");
  // Differences found whose size is not known first: they are what the next session decides.
  std::stable_partition(pending.begin(), pending.end(), [](const std::string& text) {
    return text.find("not yet known") != std::string::npos;
  });
  for (std::string& text : pending)
    outcome.reasons.push_back(std::move(text));
  for (std::string& text : biased)
    outcome.reasons.push_back(std::move(text));
  return outcome;
}

VerdictOutcome overall_verdict(const std::vector<VerdictOutcome>& scopes,
                               const std::vector<std::string>& scope_names) {
  VerdictOutcome overall;
  if (scopes.empty()) {
    overall.verdict = Verdict::inconclusive;
    overall.headline = to_string(Verdict::inconclusive);
    overall.reasons.push_back("the study holds no valid lab runs: nothing to validate against");
    return overall;
  }
  overall.verdict = Verdict::not_invalidated;
  for (std::size_t i = 0; i < scopes.size(); ++i) {
    overall.verdict = worst(overall.verdict, scopes[i].verdict);
    if (scopes[i].verdict == Verdict::inconclusive && scopes[i].runs_needed)
      overall.runs_needed = std::max(overall.runs_needed.value_or(0), *scopes[i].runs_needed);
    if (scopes[i].verdict == Verdict::inconclusive)
      overall.runs_beyond = std::max(overall.runs_beyond, scopes[i].runs_beyond);
    overall.reasons.push_back((i < scope_names.size() ? scope_names[i] : std::string("?")) + ": " +
                              scopes[i].headline);
  }
  if (overall.verdict != Verdict::inconclusive) {
    overall.runs_needed.reset();
    overall.runs_beyond = 0;
  } else if (overall.runs_beyond > 0) {
    overall.runs_needed.reset();  // a scope needs more than the forecast tried
  }
  overall.headline = overall.verdict == Verdict::inconclusive
                         ? inconclusive_headline(overall.runs_needed, overall.runs_beyond)
                         : to_string(overall.verdict);
  return overall;
}

}  // namespace preylab::analysis
