// Semantic checks of runs and instances, and the import-acceptance rule. See run_checks.hpp;
// the rule table is documented in docs/formats.md ("Semantic rules").
#include "core/run_checks.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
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
    // A robot's trial: rest -> left_nest -> (prey_gripped -> prey_deposited | gave_up) ->
    // back_in_nest -> rest; parameter updates at any time; a run may end or halt anywhere.
    {"leave-while-out", Severity::error,
     "a robot leaves the nest only from rest (it came back since it last left)"},
    {"grip-while-holding", Severity::error, "a robot grips a prey only with its gripper empty"},
    {"grip-outside-search", Severity::error,
     "a robot grips a prey only while searching (after leaving, before giving up or depositing)"},
    {"deposit-without-grip", Severity::error,
     "a robot deposits only a prey it has gripped in the same trial"},
    {"give-up-outside-search", Severity::error,
     "a robot gives up only while searching (empty-handed, after leaving)"},
    {"back-without-leave", Severity::error, "a robot comes back to the nest only after leaving it"},
    {"back-mid-trial", Severity::error,
     "a robot comes back to the nest only after depositing or giving up"},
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
    {"prey-held-twice", Severity::error,
     "a prey is held by one robot at a time (no grip of a prey another robot holds)"},
    {"prey-gripped-after-delivery", Severity::error,
     "a prey is not gripped again after it was deposited"},
    {"deposit-other-prey", Severity::error, "a robot deposits the prey it gripped"},
    {"prey-deposited-twice", Severity::error,
     "each prey of the instance is deposited at most once"},
    // An instance on its own.
    {"prey-after-end", Severity::error, "every prey appears within the instance's duration"},
    {"prey-outside-arena", Severity::error,
     "a prey lies inside the arena (distance from the nest centre <= arena_diameter_cm / 2)"},
    {"prey-in-nest", Severity::error,
     "a prey lies outside the nest (distance from the nest centre > nest_radius_cm)"},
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

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

// Collects findings, at most kMaxFindingsPerRule of each rule, then a count.
class Findings {
 public:
  explicit Findings(const RunCheckContext& context) : context_(context) {}

  void run_level(std::string_view rule, std::string message) {
    add(rule, context_.where, std::move(message));
  }
  // A finding at events[event_index]; `other` (when not kNone) is the earlier event it
  // conflicts with, named by its file:line too.
  void at_event(std::string_view rule, std::size_t event_index, std::string message,
                std::size_t other = kNone) {
    if (!admit(rule))
      return;
    SourcePosition where = locate(event_index);
    if (other != kNone) {
      const SourcePosition there = locate(other);
      message += "; the other event is at " + there.file +
                 (there.line > 0 ? ":" + std::to_string(there.line) : std::string());
    }
    push(rule, std::move(where), std::move(message));
  }
  // A rule broken where a robot's records were lost: a labelled fact instead of the rule's
  // severity, naming the rule it would break.
  void explained(std::string_view rule, std::size_t event_index, std::string message,
                 std::size_t other = kNone) {
    at_event("records-lost-inconsistency", event_index,
             std::move(message) + " (explained by the robot's lost records; rule " +
                 std::string(rule) + ")",
             other);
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
  SourcePosition locate(std::size_t event_index) const {
    return context_.locate_event ? context_.locate_event(event_index) : context_.where;
  }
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

// ---- the robot's trial and the prey's life (docs/formats.md, "Semantic rules") -------------

// Where a robot is in its trial, as its events tell it (the simulator's controller states,
// sim/world.cpp, seen through the events they log).
enum class Phase {
  rest,       // in the nest: at the start and after back_in_nest
  searching,  // after left_nest
  holding,    // after prey_gripped
  delivered,  // after prey_deposited, until back_in_nest
  homing,     // after gave_up, until back_in_nest
};

struct RobotTrack {
  bool records_lost = false;  // its download lost records: a broken transition is a note
  Phase phase = Phase::rest;
  std::size_t last = kNone;  // the event that set `phase`; kNone = the run's start
  double prey = std::nan("");
};

struct PreyLife {
  int holder = 0;               // robot holding it; 0 = none
  std::size_t gripped = kNone;  // the holder's grip
  std::size_t delivered = kNone;
};

// The rule an event of `kind` breaks in `phase` (empty when the transition is allowed) and the
// phase after it. Parameter updates may come in any phase.
std::string_view transition_rule(Phase phase, EventKind kind, Phase& next) {
  switch (kind) {
    case EventKind::left_nest:
      next = Phase::searching;
      return phase == Phase::rest ? "" : "leave-while-out";
    case EventKind::prey_gripped:
      next = Phase::holding;
      if (phase == Phase::holding)
        return "grip-while-holding";
      return phase == Phase::searching ? "" : "grip-outside-search";
    case EventKind::prey_deposited:
      next = Phase::delivered;
      return phase == Phase::holding ? "" : "deposit-without-grip";
    case EventKind::gave_up:
      next = Phase::homing;
      return phase == Phase::searching ? "" : "give-up-outside-search";
    case EventKind::back_in_nest:
      next = Phase::rest;
      if (phase == Phase::rest)
        return "back-without-leave";
      return phase == Phase::delivered || phase == Phase::homing ? "" : "back-mid-trial";
    case EventKind::parameter:
      next = phase;
      return "";
  }
  return "";
}

std::string phase_text(Phase phase) {
  switch (phase) {
    case Phase::rest:
      return "resting in the nest";
    case Phase::searching:
      return "searching";
    case Phase::holding:
      return "holding a prey";
    case Phase::delivered:
      return "just deposited";
    case Phase::homing:
      return "homing after giving up";
  }
  return "";
}

class EventChecker {
 public:
  EventChecker(const Run& run, const RunCheckContext& context, Findings& findings)
      : run_(run), instance_(context.instance), findings_(findings) {
    tracks_.reserve(run.robots.size());
    for (const Robot& robot : run.robots) {
      if (track_of(robot.id) != nullptr)
        continue;  // listed twice: robot-duplicate
      const auto slot = static_cast<int>(tracks_.size());
      tracks_.push_back(RobotTrack{});
      tracks_.back().records_lost = robot.records_lost;
      if (robot.id >= 0 && robot.id < kDenseIds) {
        if (static_cast<std::size_t>(robot.id) >= dense_.size())
          dense_.resize(static_cast<std::size_t>(robot.id) + 1, -1);
        dense_[static_cast<std::size_t>(robot.id)] = slot;
      } else {
        sparse_.emplace(robot.id, slot);
      }
    }
    if (instance_ != nullptr)
      prey_.resize(instance_->prey.size());
  }

  void check_all() {
    for (std::size_t i = 0; i < run_.events.size(); ++i) {
      const Event& event = run_.events[i];
      check_time_and_robot(i, event);
      // A copied row is reported once, as a copy, not again as a step of the robot's trial.
      if (check_duplicate(i, event))
        continue;
      if (event.kind == EventKind::parameter) {
        check_parameter(i, event);
      } else if (RobotTrack* track = track_of(event.robot)) {
        check_trial(i, event, *track);
      }
    }
  }

 private:
  void check_time_and_robot(std::size_t i, const Event& event) {
    if (event.t_ms < 0) {
      findings_.at_event("event-negative-time", i, event_text(event) + " is before the start");
    } else if (run_.duration_ms > 0 && event.t_ms > run_.duration_ms) {
      findings_.at_event(
          "event-after-end", i,
          event_text(event) + " is after the run's end at " + seconds_text(run_.duration_ms));
    }
    if (track_of(event.robot) == nullptr) {
      findings_.at_event("robot-unknown", i,
                         event_text(event) + ": robot " + std::to_string(event.robot) +
                             " is not one of the run's " + std::to_string(run_.robots.size()) +
                             " robots");
    }
  }

  // Identical rows share (t_ms, robot), so they sit in one group of the sorted events.
  bool check_duplicate(std::size_t i, const Event& event) {
    if (i > 0 && (run_.events[i - 1].t_ms != event.t_ms || run_.events[i - 1].robot != event.robot))
      group_start_ = i;
    for (std::size_t j = group_start_; j < i; ++j) {
      const Event& other = run_.events[j];
      const bool same_value =
          (std::isnan(other.value) && std::isnan(event.value)) || other.value == event.value;
      if (other.kind == event.kind && same_value) {
        findings_.at_event("duplicate-event", i, event_text(event) + " appears twice", j);
        return true;
      }
    }
    return false;
  }

  void check_parameter(std::size_t i, const Event& event) {
    // Built only for a finding: this runs once per parameter update of every run.
    const auto who = [&event] {
      return " of robot " + std::to_string(event.robot) + " at " + seconds_text(event.t_ms);
    };
    if (run_.parameter_kind == ParameterKind::leave_probability_per_s) {
      if (!std::isfinite(event.value) || event.value <= 0 || event.value > 1) {
        findings_.at_event("parameter-out-of-range", i,
                           "leave probability " + number_text(event.value) + who() +
                               " is outside (0, 1] per second");
      }
      return;
    }
    const double duration_s = static_cast<double>(run_.duration_ms) / 1000.0;
    if (!std::isfinite(event.value) || event.value < 0) {
      findings_.at_event(
          "parameter-out-of-range", i,
          "rest time " + number_text(event.value) + " s" + who() + " is not a finite time >= 0 s");
    } else if (run_.duration_ms > 0 && event.value > duration_s) {
      findings_.at_event("parameter-exceeds-run", i,
                         "rest time " + number_text(event.value) + " s" + who() +
                             " is longer than the whole run (" + number_text(duration_s) + " s)");
    }
  }

  // A robot's trial: the transition table, then the life of the prey it grips or deposits.
  void check_trial(std::size_t i, const Event& event, RobotTrack& track) {
    std::optional<std::size_t> prey;
    if (event.kind == EventKind::prey_gripped || event.kind == EventKind::prey_deposited) {
      std::size_t index = 0;
      if (!valid_prey_index(event.value, instance_, index)) {
        findings_.at_event(
            "prey-index-invalid", i,
            event_text(event) + " names prey " + number_text(event.value) +
                (instance_ != nullptr
                     ? ", but instance \"" + instance_->id + "\" has prey 0.." +
                           std::to_string(static_cast<long long>(instance_->prey.size()) - 1)
                     : std::string(", which is not a prey index")));
      } else if (!std::isnan(event.value) && instance_ != nullptr) {
        prey = index;
      }
    }
    Phase next = track.phase;
    const std::string_view rule = transition_rule(track.phase, event.kind, next);
    if (!rule.empty()) {
      const std::string message = event_text(event) + " while " + phase_text(track.phase) +
                                  " (since " +
                                  (track.last == kNone ? std::string("the run's start")
                                                       : event_text(run_.events[track.last])) +
                                  ")";
      if (track.records_lost) {
        findings_.explained(rule, i, message, track.last);
      } else {
        findings_.at_event(rule, i, message, track.last);
      }
    }
    if (prey)
      check_prey(i, event, *prey, track);
    // Leaving the holding phase (or gripping again) frees what the robot held, delivered or
    // not: a prey is held by one robot at a time.
    if (track.phase == Phase::holding)
      release(track);
    if (event.kind == EventKind::prey_gripped)
      track.prey = event.value;
    track.phase = next;
    track.last = i;
  }

  void check_prey(std::size_t i, const Event& event, std::size_t index, const RobotTrack& track) {
    PreyLife& life = prey_[index];
    const std::string name = "prey " + std::to_string(index);
    if (event.kind == EventKind::prey_gripped) {
      if (instance_->prey[index].appear_ms > event.t_ms) {
        findings_.at_event("prey-not-appeared", i,
                           event_text(event) + " grips " + name + ", which appears only at " +
                               seconds_text(instance_->prey[index].appear_ms));
      }
      if (life.delivered != kNone) {
        findings_.at_event("prey-gripped-after-delivery", i,
                           event_text(event) + " grips " + name + ", delivered before",
                           life.delivered);
      } else if (life.holder != 0 && life.holder != event.robot) {
        findings_.at_event(
            "prey-held-twice", i,
            event_text(event) + " grips " + name + ", held by robot " + std::to_string(life.holder),
            life.gripped);
      }
      life.holder = event.robot;
      life.gripped = i;
      return;
    }
    if (track.phase == Phase::holding && !std::isnan(track.prey) &&
        track.prey != static_cast<double>(index)) {
      findings_.at_event(
          "deposit-other-prey", i,
          event_text(event) + " deposits " + name + " but gripped prey " + number_text(track.prey),
          track.last);
    }
    if (life.delivered != kNone) {
      findings_.at_event("prey-deposited-twice", i,
                         event_text(event) + " deposits " + name + ", which was deposited before",
                         life.delivered);
    } else {
      life.delivered = i;
    }
    if (life.holder == event.robot)
      life.holder = 0;
  }

  void release(const RobotTrack& track) {
    if (instance_ == nullptr || std::isnan(track.prey))
      return;
    std::size_t index = 0;
    if (valid_prey_index(track.prey, instance_, index) && prey_[index].holder != 0 &&
        prey_[index].gripped == track.last)
      prey_[index].holder = 0;
  }

  const Run& run_;
  const Instance* instance_;
  Findings& findings_;
  // Robot id -> index into tracks_: a vector for the usual ids 1..colony size (one look-up per
  // event is the rules' hot path), a map for any other id.
  static constexpr int kDenseIds = 1 << 16;
  RobotTrack* track_of(int id) {
    int slot = -1;
    if (id >= 0 && id < kDenseIds) {
      if (static_cast<std::size_t>(id) < dense_.size())
        slot = dense_[static_cast<std::size_t>(id)];
    } else if (auto it = sparse_.find(id); it != sparse_.end()) {
      slot = it->second;
    }
    return slot < 0 ? nullptr : &tracks_[static_cast<std::size_t>(slot)];
  }
  std::vector<RobotTrack> tracks_;
  std::vector<int> dense_;
  std::unordered_map<int, int> sparse_;
  std::vector<PreyLife> prey_;
  std::size_t group_start_ = 0;  // first event with the same (t_ms, robot) as the current one
};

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
  EventChecker(run, context, findings).check_all();
  return findings.finish();
}

std::vector<Diagnostic> check_instance(const Instance& instance, const SourcePosition& where,
                                       const std::function<SourcePosition(std::size_t)>& locate) {
  RunCheckContext context;
  context.where = where;
  context.locate_event = locate;  // here: the position of prey[index]
  Findings findings(context);
  // Positions are written with one decimal (docs/formats.md), so 1e-9 cm only absorbs the
  // binary rounding of the comparison.
  constexpr double kSlackCm = 1e-9;
  for (std::size_t i = 0; i < instance.prey.size(); ++i) {
    const Prey& prey = instance.prey[i];
    const std::string name = "prey " + std::to_string(i) + " (appearing at " +
                             seconds_text(prey.appear_ms) + " at (" + number_text(prey.x_cm) +
                             ", " + number_text(prey.y_cm) + ") cm)";
    if (prey.appear_ms > instance.duration_ms) {
      findings.at_event(
          "prey-after-end", i,
          name + " appears after the instance's end at " + seconds_text(instance.duration_ms));
    }
    const double distance_cm = std::hypot(prey.x_cm, prey.y_cm);
    if (instance.arena_diameter_cm && distance_cm > *instance.arena_diameter_cm / 2.0 + kSlackCm) {
      findings.at_event("prey-outside-arena", i,
                        name + " lies " + number_text(distance_cm) +
                            " cm from the nest centre, outside the arena of diameter " +
                            number_text(*instance.arena_diameter_cm) + " cm");
    }
    if (instance.nest_radius_cm && distance_cm <= *instance.nest_radius_cm + kSlackCm) {
      findings.at_event("prey-in-nest", i,
                        name + " lies " + number_text(distance_cm) +
                            " cm from the nest centre, inside the nest of radius " +
                            number_text(*instance.nest_radius_cm) + " cm");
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
