// Semantic checks of runs and instances, and the import-acceptance rule. See run_checks.hpp;
// the rule table is documented in docs/formats.md ("Semantic rules").
#include "core/run_checks.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <unordered_set>

#include "core/strategy_kinds.hpp"
#include "core/table.hpp"

namespace preylab::core {

namespace {

const std::vector<SemanticRule> kRules = {
    // The run on its own.
    {"duration-invalid", Severity::error, "the run's duration must be positive"},
    {"text-invalid-utf8", Severity::error, "ids and free text must be valid UTF-8"},
    {"session-date-invalid", Severity::error,
     "a lab session's date must be an ISO 8601 calendar date (YYYY-MM-DD[THH:MM[:SS]][Z])"},
    {"parameter-kind-mismatch", Severity::error,
     "a built-in strategy's parameter kind is fixed (labella: leave_probability_per_s; alliance, "
     "li, fixed: rest_time_s)"},
    {"robot-count", Severity::error, "the run lists as many robots as its colony size"},
    {"robot-duplicate", Severity::error, "each robot id appears once in a run"},
    {"event-negative-time", Severity::error, "an event is at or after the run's start (t >= 0)"},
    {"event-after-end", Severity::error, "an event is within the run's duration"},
    {"robot-unknown", Severity::error, "an event's robot is one of the run's robots"},
    {"duplicate-event", Severity::error,
     "an event row (time, robot, kind, value) appears once; a copy would be counted twice"},
    {"parameter-out-of-range", Severity::error,
     "a leave probability is in (0, 1] per second; a rest time is finite and >= 0 s"},
    {"parameter-exceeds-run", Severity::warning, "a rest time longer than the whole run"},
    {"deposit-without-grip", Severity::error,
     "a robot deposits only a prey it has gripped (and not yet deposited or given up)"},
    {"grip-while-holding", Severity::error, "a robot grips a prey only with its gripper empty"},
    // The run against its instance.
    {"instance-missing", Severity::error,
     "the run's instance is in the same import or already in the study"},
    {"instance-hash-mismatch", Severity::error,
     "the run's instance_hash is the content hash of its instance"},
    {"setup-mismatch", Severity::error,
     "the run's prey probability is its instance's prey probability"},
    {"run-longer-than-instance", Severity::error,
     "the run is not longer than its instance's duration"},
    {"prey-index-invalid", Severity::error,
     "a gripped or deposited prey index is an index into the instance's prey list"},
    {"prey-not-appeared", Severity::error, "a prey is gripped only after it appeared"},
    {"prey-deposited-twice", Severity::error,
     "each prey of the instance is deposited at most once"},
    // An instance on its own.
    {"prey-after-end", Severity::error, "every prey appears within the instance's duration"},
    // A lab session's manifest and the files it names (reported by parsers::load_inputs).
    {"program-mismatch", Severity::error,
     "the program an RCX brick ran (PROGRAM) is the manifest run's strategy"},
    {"rcx-reused", Severity::error, "an RCX download belongs to one robot of one run"},
    // Every input file (reported by parsers::load_inputs and the line reader).
    {"not-a-regular-file", Severity::error,
     "inputs are regular files: FIFOs, devices, sockets and folders are refused without blocking"},
    {"too-large", Severity::error, "an input file is at most 4 GiB (a manifest at most 16 MiB)"},
    {"path-invalid-utf8", Severity::error, "a file name is valid UTF-8"},
    // Labelled facts of a run (stored with it, never a reason to reject).
    {"sequence-gap", Severity::note,
     "records lost in the infrared download (the brick's sequence numbers skip)"},
    {"log-full", Severity::note, "the brick stopped logging because its memory was full"},
    {"records-lost-inconsistency", Severity::note,
     "a grip/deposit order that a robot's lost records explain (the rule it would break is named)"},
};

std::string seconds_text(Millis ms) {
  return number_text(static_cast<double>(ms) / 1000.0) + " s";
}

// Collects findings, at most kMaxFindingsPerRule of each rule, then a count.
class Findings {
 public:
  explicit Findings(const RunCheckContext& context) : context_(context) {}

  void run_level(std::string_view rule, std::string message) {
    add(rule, context_.where, std::move(message));
  }
  void at_event(std::string_view rule, std::size_t event_index, std::string message) {
    if (!admit(rule))
      return;
    SourcePosition where =
        context_.locate_event ? context_.locate_event(event_index) : context_.where;
    push(rule, std::move(where), std::move(message));
  }
  // A rule broken where a robot's records were lost: a labelled fact instead of the rule's
  // severity, naming the rule it would break.
  void explained(std::string_view rule, std::size_t event_index, std::string message) {
    at_event("records-lost-inconsistency", event_index,
             std::move(message) + " (explained by the robot's lost records; rule " +
                 std::string(rule) + ")");
  }

  std::vector<Diagnostic> finish() {
    for (const auto& [rule, count] : counts_) {
      if (count > kMaxFindingsPerRule) {
        const SemanticRule* info = find_semantic_rule(rule);
        out_.push_back(Diagnostic{
            info != nullptr ? info->severity : Severity::error, context_.where, rule,
            count_of(static_cast<std::size_t>(count - kMaxFindingsPerRule), "more finding") +
                " of this rule in the run not shown"});
      }
    }
    return std::move(out_);
  }

 private:
  bool admit(std::string_view rule) { return ++counts_[std::string(rule)] <= kMaxFindingsPerRule; }
  void add(std::string_view rule, SourcePosition where, std::string message) {
    if (admit(rule))
      push(rule, std::move(where), std::move(message));
  }
  void push(std::string_view rule, SourcePosition where, std::string message) {
    const SemanticRule* info = find_semantic_rule(rule);
    out_.push_back(Diagnostic{info != nullptr ? info->severity : Severity::error, std::move(where),
                              std::string(rule), std::move(message)});
  }

  const RunCheckContext& context_;
  std::map<std::string, int> counts_;
  std::vector<Diagnostic> out_;
};

std::string event_text(const Event& event) {
  return to_string(event.kind) + " of robot " + std::to_string(event.robot) + " at " +
         seconds_text(event.t_ms);
}

void check_text(const Run& run, Findings& findings) {
  const auto check = [&](std::string_view field, const std::string& text) {
    std::size_t offset = 0;
    if (!is_valid_utf8(text, &offset)) {
      findings.run_level("text-invalid-utf8", std::string(field) +
                                                  " is not valid UTF-8 (bad byte at offset " +
                                                  std::to_string(offset) + ")");
    }
  };
  check("the strategy id", run.strategy);
  check("the instance id", run.instance_id);
  check("the session date", run.session_date);
  check("the operator", run.operator_name);
  check("the notes", run.notes);
  check("the discard reason", run.discard_reason);
  for (const auto& [name, value] : run.parameters) {
    check("a parameter name", name);
    check("parameter " + name, value);
  }
  for (const Robot& robot : run.robots)
    check("robot " + std::to_string(robot.id) + "'s label", robot.label);
}

// Is `value` a prey index into `instance` (when known)? NaN (unknown prey) passes.
bool valid_prey_index(double value, const Instance* instance, std::size_t& index) {
  if (std::isnan(value))
    return true;
  if (!std::isfinite(value) || value < 0 || value != std::floor(value))
    return false;
  if (instance != nullptr && value >= static_cast<double>(instance->prey.size()))
    return false;
  index = static_cast<std::size_t>(value);
  return true;
}

void check_events(const Run& run, const RunCheckContext& context, Findings& findings) {
  const Instance* instance = context.instance;
  std::set<int> robot_ids;
  std::set<int> lost_records;
  for (const Robot& robot : run.robots) {
    robot_ids.insert(robot.id);
    if (robot.records_lost)
      lost_records.insert(robot.id);
  }
  struct Gripper {
    bool holding = false;
    double prey = std::nan("");
  };
  std::map<int, Gripper> grippers;
  std::unordered_set<std::size_t> deposited;
  const double duration_s = static_cast<double>(run.duration_ms) / 1000.0;
  std::size_t group_start = 0;  // first event with the same (t_ms, robot) as the current one
  for (std::size_t i = 0; i < run.events.size(); ++i) {
    const Event& event = run.events[i];
    if (event.t_ms < 0) {
      findings.at_event("event-negative-time", i, event_text(event) + " is before the start");
    } else if (run.duration_ms > 0 && event.t_ms > run.duration_ms) {
      findings.at_event(
          "event-after-end", i,
          event_text(event) + " is after the run's end at " + seconds_text(run.duration_ms));
    }
    if (!robot_ids.contains(event.robot)) {
      findings.at_event("robot-unknown", i,
                        event_text(event) + ": robot " + std::to_string(event.robot) +
                            " is not one of the run's " + std::to_string(run.robots.size()) +
                            " robots");
    }
    // Duplicates: identical rows share (t_ms, robot), so they sit in one group of the sorted
    // events.
    if (i > 0 && (run.events[i - 1].t_ms != event.t_ms || run.events[i - 1].robot != event.robot))
      group_start = i;
    for (std::size_t j = group_start; j < i; ++j) {
      const Event& other = run.events[j];
      const bool same_value =
          (std::isnan(other.value) && std::isnan(event.value)) || other.value == event.value;
      if (other.kind == event.kind && same_value) {
        findings.at_event("duplicate-event", i, event_text(event) + " appears twice");
        break;
      }
    }
    const bool explained = lost_records.contains(event.robot);
    Gripper& gripper = grippers[event.robot];
    switch (event.kind) {
      case EventKind::parameter:
        if (run.parameter_kind == ParameterKind::leave_probability_per_s) {
          if (!std::isfinite(event.value) || event.value <= 0 || event.value > 1) {
            findings.at_event("parameter-out-of-range", i,
                              "leave probability " + number_text(event.value) + " of robot " +
                                  std::to_string(event.robot) + " at " + seconds_text(event.t_ms) +
                                  " is outside (0, 1] per second");
          }
        } else if (!std::isfinite(event.value) || event.value < 0) {
          findings.at_event("parameter-out-of-range", i,
                            "rest time " + number_text(event.value) + " s of robot " +
                                std::to_string(event.robot) + " at " + seconds_text(event.t_ms) +
                                " is not a finite time >= 0 s");
        } else if (run.duration_ms > 0 && event.value > duration_s) {
          findings.at_event("parameter-exceeds-run", i,
                            "rest time " + number_text(event.value) + " s of robot " +
                                std::to_string(event.robot) + " at " + seconds_text(event.t_ms) +
                                " is longer than the whole run (" + number_text(duration_s) +
                                " s)");
        }
        break;
      case EventKind::prey_gripped:
      case EventKind::prey_deposited: {
        std::size_t index = 0;
        if (!valid_prey_index(event.value, instance, index)) {
          findings.at_event(
              "prey-index-invalid", i,
              event_text(event) + " names prey " + number_text(event.value) +
                  (instance != nullptr
                       ? ", but instance \"" + instance->id + "\" has prey 0.." +
                             std::to_string(static_cast<long long>(instance->prey.size()) - 1)
                       : std::string(", which is not a prey index")));
          break;
        }
        const bool known = !std::isnan(event.value);
        if (event.kind == EventKind::prey_gripped) {
          if (known && instance != nullptr && instance->prey[index].appear_ms > event.t_ms) {
            findings.at_event("prey-not-appeared", i,
                              event_text(event) + " grips prey " + std::to_string(index) +
                                  ", which appears only at " +
                                  seconds_text(instance->prey[index].appear_ms));
          }
          if (gripper.holding) {
            const std::string message = event_text(event) + " while already holding a prey";
            explained ? findings.explained("grip-while-holding", i, message)
                      : findings.at_event("grip-while-holding", i, message);
          }
          gripper.holding = true;
          gripper.prey = event.value;
        } else {
          if (!gripper.holding) {
            const std::string message = event_text(event) + " with nothing gripped";
            explained ? findings.explained("deposit-without-grip", i, message)
                      : findings.at_event("deposit-without-grip", i, message);
          }
          if (known && !deposited.insert(index).second) {
            findings.at_event("prey-deposited-twice", i,
                              event_text(event) + " deposits prey " + std::to_string(index) +
                                  ", which was deposited before");
          }
          gripper.holding = false;
        }
        break;
      }
      case EventKind::gave_up:
      case EventKind::back_in_nest:
      case EventKind::left_nest:
        // A trial ends empty-handed on giving up; a new trial starts with an empty gripper.
        gripper.holding = false;
        break;
    }
  }
}

}  // namespace

const std::vector<SemanticRule>& semantic_rules() {
  return kRules;
}

const SemanticRule* find_semantic_rule(std::string_view id) {
  for (const SemanticRule& rule : kRules) {
    if (rule.id == id)
      return &rule;
  }
  return nullptr;
}

std::vector<Diagnostic> check_run(const Run& run, const RunCheckContext& context) {
  Findings findings(context);
  if (run.duration_ms <= 0)
    findings.run_level("duration-invalid",
                       "the run's duration " + seconds_text(run.duration_ms) + " is not positive");
  check_text(run, findings);
  if (run.source == RunSource::real && !run.session_date.empty() &&
      !is_iso8601_date(run.session_date) && is_valid_utf8(run.session_date)) {
    findings.run_level("session-date-invalid",
                       "the session date \"" + run.session_date + "\" is not an ISO 8601 date");
  }
  if (auto builtin = builtin_parameter_kind(run.strategy);
      builtin && *builtin != run.parameter_kind) {
    findings.run_level("parameter-kind-mismatch",
                       "strategy " + run.strategy + " learns a " + to_string(*builtin) +
                           ", but the run declares " + to_string(run.parameter_kind));
  }
  if (static_cast<int>(run.robots.size()) != run.setup.colony_size) {
    findings.run_level("robot-count", "colony_size is " + std::to_string(run.setup.colony_size) +
                                          " but the run has " + std::to_string(run.robots.size()) +
                                          " robots");
  }
  std::set<int> seen;
  for (const Robot& robot : run.robots) {
    if (!seen.insert(robot.id).second)
      findings.run_level("robot-duplicate",
                         "robot " + std::to_string(robot.id) + " is listed twice");
  }
  if (const Instance* instance = context.instance) {
    if (!run.instance_hash.empty() && !instance->content_hash.empty() &&
        run.instance_hash != instance->content_hash) {
      findings.run_level("instance-hash-mismatch",
                         "instance_hash " + run.instance_hash + " differs from the content hash " +
                             instance->content_hash + " of instance \"" + instance->id + "\"");
    }
    if (std::fabs(run.setup.prey_probability - instance->prey_probability) > 1e-12) {
      findings.run_level("setup-mismatch", "the run's prey probability " +
                                               number_text(run.setup.prey_probability) +
                                               " differs from instance \"" + instance->id +
                                               "\"'s " + number_text(instance->prey_probability));
    }
    if (run.duration_ms > instance->duration_ms) {
      findings.run_level("run-longer-than-instance",
                         "the run lasts " + seconds_text(run.duration_ms) + " but instance \"" +
                             instance->id + "\" lasts " + seconds_text(instance->duration_ms));
    }
  } else {
    findings.run_level("instance-missing",
                       "instance \"" + run.instance_id +
                           "\" is neither in this import nor in the study; import its instance "
                           "file too");
  }
  check_events(run, context, findings);
  return findings.finish();
}

std::vector<Diagnostic> check_instance(const Instance& instance, const SourcePosition& where) {
  RunCheckContext context;
  context.where = where;
  Findings findings(context);
  for (const Prey& prey : instance.prey) {
    if (prey.appear_ms > instance.duration_ms) {
      findings.run_level("prey-after-end", "a prey appears at " + seconds_text(prey.appear_ms) +
                                               ", after the instance's end at " +
                                               seconds_text(instance.duration_ms));
    }
  }
  return findings.finish();
}

bool is_iso8601_date(std::string_view text) {
  const auto digits = [&](std::size_t at, std::size_t count, int& out) {
    if (at + count > text.size())
      return false;
    out = 0;
    for (std::size_t i = at; i < at + count; ++i) {
      if (text[i] < '0' || text[i] > '9')
        return false;
      out = out * 10 + (text[i] - '0');
    }
    return true;
  };
  int year = 0, month = 0, day = 0;
  if (!digits(0, 4, year) || text.size() < 10 || text[4] != '-' || !digits(5, 2, month) ||
      text[7] != '-' || !digits(8, 2, day)) {
    return false;
  }
  const std::chrono::year_month_day date{std::chrono::year{year},
                                         std::chrono::month{static_cast<unsigned>(month)},
                                         std::chrono::day{static_cast<unsigned>(day)}};
  if (!date.ok())
    return false;
  std::size_t at = 10;
  if (at == text.size())
    return true;
  if (text[at] != 'T' && text[at] != ' ')
    return false;
  int hour = 0, minute = 0, second = 0;
  if (!digits(at + 1, 2, hour) || at + 3 >= text.size() || text[at + 3] != ':' ||
      !digits(at + 4, 2, minute) || hour > 23 || minute > 59) {
    return false;
  }
  at += 6;
  if (at < text.size() && text[at] == ':') {
    if (!digits(at + 1, 2, second) || second > 60)
      return false;
    at += 3;
    if (at < text.size() && text[at] == '.') {
      std::size_t end = at + 1;
      while (end < text.size() && text[end] >= '0' && text[end] <= '9')
        ++end;
      if (end == at + 1)
        return false;
      at = end;
    }
  }
  if (at == text.size())
    return true;
  if (text[at] == 'Z')
    return at + 1 == text.size();
  if (text[at] == '+' || text[at] == '-') {
    int offset_hour = 0, offset_minute = 0;
    return at + 6 == text.size() && digits(at + 1, 2, offset_hour) && text[at + 3] == ':' &&
           digits(at + 4, 2, offset_minute) && offset_hour <= 23 && offset_minute <= 59;
  }
  return false;
}

bool is_valid_utf8(std::string_view text, std::size_t* bad_offset) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t size = text.size();
  std::size_t i = 0;
  while (i < size) {
    const unsigned char lead = bytes[i];
    if (lead < 0x80) {
      ++i;
      continue;
    }
    std::size_t length = 0;
    std::uint32_t code = 0;
    std::uint32_t minimum = 0;
    if ((lead & 0xE0) == 0xC0) {
      length = 2, code = lead & 0x1Fu, minimum = 0x80;
    } else if ((lead & 0xF0) == 0xE0) {
      length = 3, code = lead & 0x0Fu, minimum = 0x800;
    } else if ((lead & 0xF8) == 0xF0) {
      length = 4, code = lead & 0x07u, minimum = 0x10000;
    } else {
      if (bad_offset != nullptr)
        *bad_offset = i;
      return false;
    }
    if (i + length > size) {
      if (bad_offset != nullptr)
        *bad_offset = i;
      return false;
    }
    for (std::size_t k = 1; k < length; ++k) {
      if ((bytes[i + k] & 0xC0) != 0x80) {
        if (bad_offset != nullptr)
          *bad_offset = i;
        return false;
      }
      code = (code << 6) | (bytes[i + k] & 0x3Fu);
    }
    if (code < minimum || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) {
      if (bad_offset != nullptr)
        *bad_offset = i;
      return false;
    }
    i += length;
  }
  return true;
}

ImportAcceptance accept_import(const std::vector<Diagnostic>& diagnostics, bool lenient) {
  ImportAcceptance out;
  for (const Diagnostic& d : diagnostics) {
    switch (d.severity) {
      case Severity::error:
        ++out.errors;
        break;
      case Severity::warning:
        ++out.warnings;
        break;
      case Severity::note:
        ++out.notes;
        break;
    }
  }
  if (out.errors > 0) {
    out.refusal = count_of(static_cast<std::size_t>(out.errors), "error") + ", " +
                  count_of(static_cast<std::size_t>(out.warnings), "warning");
  } else if (out.warnings > 0 && !lenient) {
    out.refusal = count_of(static_cast<std::size_t>(out.warnings), "warning") +
                  " (--strict); pass --lenient to import the runs with their warnings "
                  "recorded";
  }
  return out;
}

std::vector<std::string> summarize_diagnostics(const std::vector<Diagnostic>& diagnostics,
                                               Severity severity, std::size_t max_files) {
  std::map<std::string, int> per_rule;
  std::map<std::string, int> per_file;
  for (const Diagnostic& d : diagnostics) {
    if (d.severity != severity)
      continue;
    ++per_rule[d.code.empty() ? std::string("(no code)") : d.code];
    ++per_file[d.where.file.empty() ? std::string("<input>") : d.where.file];
  }
  std::vector<std::string> lines;
  lines.reserve(per_rule.size());
  for (const auto& [rule, count] : per_rule)
    lines.push_back(rule + ": " + std::to_string(count));
  std::vector<std::pair<std::string, int>> files(per_file.begin(), per_file.end());
  std::stable_sort(files.begin(), files.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  for (std::size_t i = 0; i < files.size() && i < max_files; ++i)
    lines.push_back("  " + files[i].first + ": " + std::to_string(files[i].second));
  if (max_files > 0 && files.size() > max_files)
    lines.push_back("  ... and " + count_of(files.size() - max_files, "more file"));
  return lines;
}

}  // namespace preylab::core
