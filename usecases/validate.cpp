#include "usecases/validate.hpp"

#include <set>
#include <utility>

#include "analysis/results.hpp"
#include "core/table.hpp"

namespace preylab::usecases {

namespace v = analysis;

namespace {

// A margin given now must be the one the study fixed for that metric's members at their first
// look: a sequence keeps one margin band (docs/validation.md, "Looks"). `kind` is "level" or
// "effect"; the ledger member keys are "SCOPE|METRIC|KIND|...". Empty when every margin agrees.
std::optional<std::string> margin_conflict(const std::map<v::Metric, v::Margin>& margins,
                                           const std::map<v::Metric, std::string>& given,
                                           const core::ValidationLedger& ledger,
                                           const std::string& option, const std::string& kind) {
  for (const auto& [metric, margin] : margins) {
    const std::string part = "|" + v::metric_name(metric) + "|" + kind + "|";
    const std::string asked = v::margin_text(margin);
    const core::ValidationMarginRecord* fixed = nullptr;
    for (const core::ValidationMarginRecord& record : ledger.margins) {
      if (record.member.find(part) == std::string::npos)
        continue;
      const auto stored = v::margin_from_text(record.rule);
      if (stored && v::margin_text(*stored) == asked)
        continue;
      if (fixed == nullptr || record.first_look < fixed->first_look)
        fixed = &record;
    }
    if (fixed != nullptr) {
      const std::string name = v::metric_name(metric);
      const auto it = given.find(metric);
      std::string message = option;
      message += " ";
      if (it == given.end()) {
        message += name;
        message += "=";
        message += asked;
      } else {
        message += it->second;
      }
      message += " differs from the margin this study fixed for ";
      message += name;
      message += " ";
      message += kind;
      message += "s at look ";
      message += std::to_string(fixed->first_look);
      message += " (";
      message += name;
      message += "=";
      message += fixed->rule;
      message +=
          "): a member's margin is fixed at its first look so that its confidence sequence "
          "keeps one band; give ";
      message += option;
      message += " ";
      message += name;
      message += "=";
      message += fixed->rule;
      message += " or leave it out (nothing written)";
      return message;
    }
  }
  return std::nullopt;
}

// The rules the study fixed for a kind's members of each metric, when they agree: a metric not
// asked keeps the study's rule for members seen for the first time too.
void add_stored_margins(std::map<v::Metric, v::Margin>& margins,
                        const core::ValidationLedger& ledger, const std::string& kind) {
  for (v::Metric metric : v::kMetrics) {
    if (margins.contains(metric))
      continue;
    const std::string part = "|" + v::metric_name(metric) + "|" + kind + "|";
    std::set<std::string> rules;
    for (const core::ValidationMarginRecord& record : ledger.margins) {
      if (record.member.find(part) == std::string::npos)
        continue;
      const auto stored = v::margin_from_text(record.rule);
      rules.insert(stored ? v::margin_text(*stored) : record.rule);
    }
    if (rules.size() == 1) {
      if (const auto stored = v::margin_from_text(*rules.begin()))
        margins[metric] = *stored;
    }
  }
}

}  // namespace

core::Expected<v::ValidationOptions> validation_options(const core::StudyStore& store,
                                                        const std::string& path,
                                                        ValidateRequest request) {
  v::ValidationOptions options = std::move(request.options);
  auto ledger = store.load_validation_ledger();
  if (!ledger.ok()) {
    return failure(ledger.take_diagnostics(), "unreadable-looks",
                   "cannot read the validation looks of the study " + path);
  }
  options.ledger = std::move(ledger.value());
  const std::size_t looks = options.ledger.looks.size();
  if (options.design == v::ValidationDesign::fixed && looks > 0) {
    return failure({}, "fixed-after-look",
                   "--design fixed: this study recorded " + core::count_of(looks, "look") +
                       "; a fixed-N test is valid only once, before any look — use the "
                       "default anytime design (nothing written)");
  }
  for (const auto& conflict : {margin_conflict(options.margins, request.margins_given,
                                               options.ledger, "--margin", "level"),
                               margin_conflict(options.effect_margins, request.effect_margins_given,
                                               options.ledger, "--effect-margin", "effect")}) {
    if (conflict)
      return failure({}, "margin-fixed", *conflict);
  }
  add_stored_margins(options.margins, options.ledger, "level");
  add_stored_margins(options.effect_margins, options.ledger, "effect");
  return options;
}

Validation validate(StudyInput study, v::ValidationOptions options) {
  Validation out{std::move(study), std::move(options), {}, {}};
  out.result = v::validate(out.study.data, out.options);
  out.looks = v::validation_looks(out.study.data, out.result, out.options.ledger);
  return out;
}

core::Expected<LookRecording> record_look(core::StudyStore& store,
                                          const v::ValidationResult& result,
                                          const std::vector<v::LookSummary>& looks,
                                          const std::string& report) {
  std::optional<core::ValidationLookRecord> look;
  std::vector<core::ValidationMarginRecord> new_margins;
  if (result.anytime && result.anytime->new_look) {
    look = result.anytime->new_look;
    new_margins = result.anytime->new_margins;
  } else if (result.design == v::ValidationDesign::fixed) {
    look = v::fixed_look_record(looks);
  }
  LookRecording recording;
  if (!look)
    return recording;
  auto recorded = store.record_validation_look(*look, new_margins);
  if (!recorded.ok()) {
    return failure(recorded.take_diagnostics(), "look-not-recorded",
                   "the report " + report +
                       " was written, but its look was not recorded in the study; run validate "
                       "again");
  }
  recording.look = recorded.value();
  recording.cells = static_cast<int>(look->cells.size());
  recording.margins = static_cast<int>(new_margins.size());
  return recording;
}

}  // namespace preylab::usecases
