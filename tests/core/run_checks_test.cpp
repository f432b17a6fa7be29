// The semantic rules (core/run_checks.hpp, docs/formats.md "Semantic rules"): a valid run passes
// every rule; each corruption below breaks exactly the rule named and is reported at the
// position the caller's locator gives.
#include "core/run_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace preylab::core {
namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

Instance test_instance() {
  Instance instance;
  instance.id = "p0.01-s0001";
  instance.content_hash = std::string(64, 'b');
  instance.duration_ms = 3'600'000;
  instance.prey_probability = 0.01;
  for (int i = 0; i < 10; ++i)
    instance.prey.push_back(Prey{i * 100'000, 10.0, 20.0});
  return instance;
}

void sort_events(Run& run) {
  std::stable_sort(run.events.begin(), run.events.end(), [](const Event& a, const Event& b) {
    return a.t_ms != b.t_ms ? a.t_ms < b.t_ms : a.robot < b.robot;
  });
}

// Two robots, each with one successful and one failed trial.
Run test_run() {
  core::Run run;
  run.source = RunSource::sim;
  run.setup = Setup{2, 0.01};
  run.strategy = "labella";
  run.parameter_kind = ParameterKind::leave_probability_per_s;
  run.instance_id = "p0.01-s0001";
  run.instance_hash = std::string(64, 'b');
  run.duration_ms = 3'600'000;
  run.robots = {Robot{1, ""}, Robot{2, ""}};
  for (int r = 1; r <= 2; ++r) {
    const Millis t = 200'000 * r;
    run.events.push_back({t, r, EventKind::left_nest, kNan});
    run.events.push_back({t + 10'000, r, EventKind::prey_gripped, static_cast<double>(r)});
    run.events.push_back({t + 20'000, r, EventKind::prey_deposited, static_cast<double>(r)});
    run.events.push_back({t + 21'000, r, EventKind::back_in_nest, kNan});
    run.events.push_back({t + 21'000, r, EventKind::parameter, 0.02});
    run.events.push_back({t + 900'000, r, EventKind::left_nest, kNan});
    run.events.push_back({t + 1'128'000, r, EventKind::gave_up, kNan});
    run.events.push_back({t + 1'130'000, r, EventKind::back_in_nest, kNan});
  }
  sort_events(run);
  return run;
}

std::vector<Diagnostic> check(const Run& run, const Instance* instance) {
  RunCheckContext context;
  context.instance = instance;
  context.where = SourcePosition{"run.simlog", 1, 0};
  // Event i is on line 100 + i of the test's imaginary file.
  context.locate_event = [](std::size_t index) {
    return SourcePosition{"run.simlog", 100 + static_cast<int>(index), 0};
  };
  return check_run(run, context);
}

std::string codes(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const auto& d : diagnostics)
    out += d.to_string() + "\n";
  return out;
}

// The rules the tests below break (expect_only() checks that a test's rule is listed); the
// last test checks that every rule of the table is listed here or tested elsewhere. (ctest runs
// each test in its own process, so the list is written out rather than collected.)
const std::set<std::string> kTestedHere = {"duration-invalid",
                                           "text-invalid-utf8",
                                           "session-date-invalid",
                                           "parameter-kind-mismatch",
                                           "robot-count",
                                           "robot-duplicate",
                                           "event-negative-time",
                                           "event-after-end",
                                           "robot-unknown",
                                           "duplicate-event",
                                           "parameter-out-of-range",
                                           "parameter-exceeds-run",
                                           "deposit-without-grip",
                                           "grip-while-holding",
                                           "leave-while-out",
                                           "grip-outside-search",
                                           "give-up-outside-search",
                                           "back-without-leave",
                                           "back-mid-trial",
                                           "prey-held-twice",
                                           "prey-gripped-after-delivery",
                                           "deposit-other-prey",
                                           "prey-outside-arena",
                                           "prey-in-nest",
                                           "records-lost-inconsistency",
                                           "instance-missing",
                                           "instance-hash-mismatch",
                                           "setup-mismatch",
                                           "run-longer-than-instance",
                                           "prey-index-invalid",
                                           "prey-not-appeared",
                                           "prey-deposited-twice",
                                           "prey-after-end"};
struct Covered {
  void insert(const std::string& rule) { EXPECT_TRUE(kTestedHere.contains(rule)) << rule; }
};
Covered covered() {
  return {};
}

// Asserts that `diagnostics` hold `rule` with the rule's severity and nothing of another rule.
void expect_only(const std::vector<Diagnostic>& diagnostics, const std::string& rule) {
  covered().insert(rule);
  const SemanticRule* info = find_semantic_rule(rule);
  ASSERT_NE(info, nullptr) << rule;
  ASSERT_FALSE(diagnostics.empty()) << "expected " << rule;
  for (const auto& d : diagnostics) {
    EXPECT_EQ(d.code, rule) << codes(diagnostics);
    EXPECT_EQ(d.severity, info->severity) << d.to_string();
  }
}

TEST(RunChecks, TheValidRunPassesEveryRule) {
  const Instance instance = test_instance();
  EXPECT_TRUE(check(test_run(), &instance).empty()) << codes(check(test_run(), &instance));
  EXPECT_TRUE(check_instance(instance, {"i.instance", 0, 0}).empty());
}

TEST(RunChecks, DurationInvalid) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  run.duration_ms = 0;
  auto d = check(run, &instance);
  // Every event is then after the end as well; the duration rule is the one named first.
  ASSERT_FALSE(d.empty());
  EXPECT_EQ(d.front().code, "duration-invalid");
  covered().insert("duration-invalid");
}

TEST(RunChecks, TextInvalidUtf8) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  run.notes = "caf\xC3";  // truncated two-byte sequence
  expect_only(check(run, &instance), "text-invalid-utf8");
  run = test_run();
  run.parameters["speed"] = "\xFF";
  expect_only(check(run, &instance), "text-invalid-utf8");
}

TEST(RunChecks, SessionDateInvalid) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  run.source = RunSource::real;
  run.seed.reset();
  for (const char* date : {"yesterday", "2005-02-30", "2005-13-01", "2005-03-14T25:00"}) {
    run.session_date = date;
    expect_only(check(run, &instance), "session-date-invalid");
  }
  for (const char* date :
       {"2005-03-14", "2004-02-29", "2005-03-14T10:30:00Z", "2005-03-14T10:30:00.5+01:00"}) {
    run.session_date = date;
    EXPECT_TRUE(check(run, &instance).empty()) << date;
  }
}

TEST(RunChecks, ParameterKindMismatch) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  run.strategy = "li";  // li learns a rest time; the events carry probabilities (still >= 0)
  expect_only(check(run, &instance), "parameter-kind-mismatch");
}

TEST(RunChecks, RobotCountAndDuplicate) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  run.setup.colony_size = 3;
  expect_only(check(run, &instance), "robot-count");
  run = test_run();
  run.robots = {Robot{1, ""}, Robot{1, ""}};
  // Robot 2's events then belong to no robot of the run.
  auto d = check(run, &instance);
  EXPECT_TRUE(std::any_of(d.begin(), d.end(), [](const Diagnostic& x) {
    return x.code == "robot-duplicate";
  })) << codes(d);
  covered().insert("robot-duplicate");
}

TEST(RunChecks, EventTimesOutsideTheRun) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  // A parameter update: at any time a robot's trial allows it, so only the time is wrong.
  run.events.insert(run.events.begin(), Event{-500, 1, EventKind::parameter, 0.02});
  auto d = check(run, &instance);
  expect_only(d, "event-negative-time");
  EXPECT_EQ(d[0].where.line, 100);  // event 0, positioned by the locator

  run = test_run();
  run.duration_ms = 1'000'000;  // the manifest says 1000 s, the events go on to 1530 s
  d = check(run, &instance);
  expect_only(d, "event-after-end");
  EXPECT_GT(d[0].where.line, 100);
}

TEST(RunChecks, RobotUnknown) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  run.events.push_back({3'000'000, 7, EventKind::left_nest, kNan});
  auto d = check(run, &instance);
  expect_only(d, "robot-unknown");
  EXPECT_EQ(d[0].where.line, 100 + static_cast<int>(run.events.size()) - 1);
}

TEST(RunChecks, DuplicateEvent) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  // A copied "back in nest" row (the same time, robot, kind and value).
  const auto it = std::find_if(run.events.begin(), run.events.end(),
                               [](const Event& e) { return e.kind == EventKind::back_in_nest; });
  run.events.insert(it + 1, *it);
  expect_only(check(run, &instance), "duplicate-event");
}

TEST(RunChecks, ParameterOutOfRange) {
  const Instance instance = test_instance();
  for (double value : {-0.5, 1.5, 0.0, 1e308}) {
    core::Run run = test_run();
    for (auto& e : run.events) {
      if (e.kind == EventKind::parameter)
        e.value = value;
    }
    expect_only(check(run, &instance), "parameter-out-of-range");
  }
  core::Run rest = test_run();
  rest.strategy = "li";
  rest.parameter_kind = ParameterKind::rest_time_s;
  for (auto& e : rest.events) {
    if (e.kind == EventKind::parameter)
      e.value = -1.0;
  }
  expect_only(check(rest, &instance), "parameter-out-of-range");
}

TEST(RunChecks, ParameterExceedsRun) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  run.strategy = "li";
  run.parameter_kind = ParameterKind::rest_time_s;
  for (auto& e : run.events) {
    if (e.kind == EventKind::parameter)
      e.value = 1e308;  // finite, but longer than any run
  }
  expect_only(check(run, &instance), "parameter-exceeds-run");
}

TEST(RunChecks, DepositWithoutGripAndGripWhileHolding) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  std::erase_if(run.events,
                [](const Event& e) { return e.robot == 1 && e.kind == EventKind::prey_gripped; });
  expect_only(check(run, &instance), "deposit-without-grip");

  // Robot 1 grips prey 1 at 210 s and again at 215 s before depositing it at 220 s.
  run = test_run();
  run.events.push_back({215'000, 1, EventKind::prey_gripped, 1.0});
  sort_events(run);
  expect_only(check(run, &instance), "grip-while-holding");
}

// ---- the robot's trial: one test per transition rule ---------------------------------------

// `run` without the `nth` event of `kind` of `robot`.
core::Run without(core::Run run, int robot, EventKind kind, int nth = 0) {
  for (auto it = run.events.begin(); it != run.events.end(); ++it) {
    if (it->robot == robot && it->kind == kind && nth-- == 0) {
      run.events.erase(it);
      break;
    }
  }
  return run;
}

core::Run with(core::Run run, const Event& event) {
  run.events.push_back(event);
  sort_events(run);
  return run;
}

TEST(RunChecks, LeaveWhileOutIsASecondLeaveWithoutReturn) {
  const Instance instance = test_instance();
  // Robot 1 leaves at 200 s, loses nothing, and leaves again at 1100 s without coming back
  // (its first trial's grip, deposit and return removed).
  core::Run run = test_run();
  run = without(run, 1, EventKind::prey_gripped);
  run = without(run, 1, EventKind::prey_deposited);
  run = without(run, 1, EventKind::back_in_nest);
  const auto d = check(run, &instance);
  expect_only(d, "leave-while-out");
  // Both events: the second leave (line of the finding) and the first (named in the message).
  EXPECT_NE(d[0].message.find("left_nest of robot 1 at 200 s"), std::string::npos) << d[0].message;
  EXPECT_NE(d[0].message.find("run.simlog:100"), std::string::npos) << d[0].message;
}

TEST(RunChecks, BackWithoutLeave) {
  const Instance instance = test_instance();
  const auto d = check(with(test_run(), {100'000, 1, EventKind::back_in_nest, kNan}), &instance);
  expect_only(d, "back-without-leave");
  EXPECT_NE(d[0].message.find("the run's start"), std::string::npos) << d[0].message;
  EXPECT_EQ(d[0].where.line, 100);  // the first event of the sorted run
}

TEST(RunChecks, BackMidTrial) {
  const Instance instance = test_instance();
  // Robot 2 comes back from its second trial without giving up.
  expect_only(check(without(test_run(), 2, EventKind::gave_up), &instance), "back-mid-trial");
}

TEST(RunChecks, GiveUpOutsideSearch) {
  const Instance instance = test_instance();
  // Robot 2 gives up twice in its second trial (1328 s, then 1329 s).
  expect_only(check(with(test_run(), {1'329'000, 2, EventKind::gave_up, kNan}), &instance),
              "give-up-outside-search");
}

TEST(RunChecks, GripOutsideSearch) {
  const Instance instance = test_instance();
  // Robot 1 deposits at 220 s, then grips (and deposits) an unknown prey before coming back.
  core::Run run = with(test_run(), {220'000, 1, EventKind::prey_gripped, kNan});
  run = with(run, {220'500, 1, EventKind::prey_deposited, kNan});
  expect_only(check(run, &instance), "grip-outside-search");
}

// ---- the prey's life ---------------------------------------------------------------------

// Two robots and `events`, sorted.
core::Run two_robots(std::vector<Event> events) {
  core::Run run = test_run();
  run.events = std::move(events);
  sort_events(run);
  return run;
}

TEST(RunChecks, PreyHeldTwice) {
  const Instance instance = test_instance();
  const auto d = check(two_robots({{10'000, 1, EventKind::left_nest, kNan},
                                   {11'000, 2, EventKind::left_nest, kNan},
                                   {20'000, 1, EventKind::prey_gripped, 0.0},
                                   {25'000, 2, EventKind::prey_gripped, 0.0},
                                   {30'000, 2, EventKind::prey_deposited, 0.0},
                                   {30'000, 2, EventKind::back_in_nest, kNan},
                                   {40'000, 1, EventKind::prey_deposited, kNan},
                                   {40'000, 1, EventKind::back_in_nest, kNan}}),
                       &instance);
  expect_only(d, "prey-held-twice");
  EXPECT_EQ(d[0].where.line, 103);  // robot 2's grip
  EXPECT_NE(d[0].message.find("run.simlog:102"), std::string::npos) << d[0].message;
}

TEST(RunChecks, PreyGrippedAfterDelivery) {
  const Instance instance = test_instance();
  expect_only(check(two_robots({{10'000, 1, EventKind::left_nest, kNan},
                                {20'000, 1, EventKind::prey_gripped, 0.0},
                                {30'000, 1, EventKind::prey_deposited, 0.0},
                                {30'000, 1, EventKind::back_in_nest, kNan},
                                {40'000, 2, EventKind::left_nest, kNan},
                                {50'000, 2, EventKind::prey_gripped, 0.0},
                                {60'000, 2, EventKind::prey_deposited, kNan},
                                {60'000, 2, EventKind::back_in_nest, kNan}}),
                    &instance),
              "prey-gripped-after-delivery");
}

TEST(RunChecks, DepositOtherPrey) {
  const Instance instance = test_instance();
  expect_only(check(two_robots({{10'000, 1, EventKind::left_nest, kNan},
                                {20'000, 1, EventKind::prey_gripped, 0.0},
                                {30'000, 1, EventKind::prey_deposited, 1.0},
                                {30'000, 1, EventKind::back_in_nest, kNan}}),
                    &instance),
              "deposit-other-prey");
}

// ---- positions against the instance's geometry -----------------------------------------

Instance geometric_instance() {
  Instance instance = test_instance();
  instance.arena_diameter_cm = 240.0;  // the example of docs/formats.md §1
  instance.nest_radius_cm = 30.0;
  for (Prey& prey : instance.prey)
    prey.x_cm = 50.0;  // 53.9 cm from the centre with y = 20
  return instance;
}

TEST(RunChecks, PreyPositionsInsideTheArenaOutsideTheNest) {
  EXPECT_TRUE(check_instance(geometric_instance(), {"i.instance", 0, 0}).empty());
  const auto locate = [](std::size_t index) {
    return SourcePosition{"i.instance", 10 + static_cast<int>(index), 0};
  };
  Instance outside = geometric_instance();
  outside.prey[3] = Prey{300'000, 100.0, 80.0};  // 128.1 cm > 120 cm
  auto d = check_instance(outside, {"i.instance", 0, 0}, locate);
  expect_only(d, "prey-outside-arena");
  EXPECT_EQ(d[0].where.line, 13);
  Instance on_wall = geometric_instance();
  on_wall.prey[3] = Prey{300'000, 120.0, 0.0};  // on the wall: still inside
  EXPECT_TRUE(check_instance(on_wall, {"i.instance", 0, 0}).empty());
  Instance in_nest = geometric_instance();
  in_nest.prey[2] = Prey{200'000, 30.0, 0.0};  // on the nest's edge counts as in the nest
  d = check_instance(in_nest, {"i.instance", 0, 0}, locate);
  expect_only(d, "prey-in-nest");
  EXPECT_EQ(d[0].where.line, 12);
  // Without the geometry in the header nothing is known about positions.
  Instance unknown = in_nest;
  unknown.nest_radius_cm.reset();
  EXPECT_TRUE(check_instance(unknown, {"i.instance", 0, 0}).empty());
}

TEST(RunChecks, LostRecordsTurnEveryTransitionRuleIntoANote) {
  const Instance instance = test_instance();
  // A lost back_in_nest record: the robot seems to leave twice.
  core::Run run = without(test_run(), 1, EventKind::back_in_nest);
  run.robots[0].records_lost = true;
  const auto d = check(run, &instance);
  expect_only(d, "records-lost-inconsistency");
  EXPECT_NE(d[0].message.find("leave-while-out"), std::string::npos) << d[0].message;
}

TEST(RunChecks, LostRecordsTurnGripOrderIntoANote) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  run.robots[0].records_lost = true;
  std::erase_if(run.events,
                [](const Event& e) { return e.robot == 1 && e.kind == EventKind::prey_gripped; });
  auto d = check(run, &instance);
  expect_only(d, "records-lost-inconsistency");
  EXPECT_NE(d[0].message.find("deposit-without-grip"), std::string::npos) << d[0].message;
  EXPECT_TRUE(accept_import(d, /*lenient=*/false).accepted());
}

TEST(RunChecks, InstanceMissingAndHashMismatch) {
  expect_only(check(test_run(), nullptr), "instance-missing");
  Instance other = test_instance();
  other.content_hash = std::string(64, 'c');
  expect_only(check(test_run(), &other), "instance-hash-mismatch");
}

TEST(RunChecks, SetupMismatch) {
  Instance instance = test_instance();
  instance.prey_probability = 0.02;
  expect_only(check(test_run(), &instance), "setup-mismatch");
}

TEST(RunChecks, RunLongerThanInstance) {
  Instance instance = test_instance();
  instance.duration_ms = 1'800'000;
  core::Run run = test_run();
  expect_only(check(run, &instance), "run-longer-than-instance");
}

TEST(RunChecks, PreyIndexInvalid) {
  const Instance instance = test_instance();
  for (double value : {10.0, -1.0, 1.5}) {
    core::Run run = test_run();
    for (auto& e : run.events) {
      if (e.robot == 2 &&
          (e.kind == EventKind::prey_gripped || e.kind == EventKind::prey_deposited))
        e.value = value;
    }
    expect_only(check(run, &instance), "prey-index-invalid");
  }
}

TEST(RunChecks, PreyNotAppeared) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  for (auto& e : run.events) {
    // Robot 1 grips prey 9 at 210 s; it appears only at 900 s.
    if (e.robot == 1 && (e.kind == EventKind::prey_gripped || e.kind == EventKind::prey_deposited))
      e.value = 9.0;
  }
  expect_only(check(run, &instance), "prey-not-appeared");
}

TEST(RunChecks, PreyDepositedTwice) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  for (auto& e : run.events) {
    // Robot 2 grips a prey of unknown index (a CSV's NA) and deposits prey 1, which robot 1
    // already delivered.
    if (e.robot == 2 && e.kind == EventKind::prey_gripped)
      e.value = kNan;
    if (e.robot == 2 && e.kind == EventKind::prey_deposited)
      e.value = 1.0;
  }
  expect_only(check(run, &instance), "prey-deposited-twice");
}

TEST(RunChecks, PreyAfterEnd) {
  Instance instance = test_instance();
  instance.prey.push_back(Prey{3'700'000, 0.0, 0.0});
  const auto d = check_instance(instance, {"i.instance", 0, 0});
  expect_only(d, "prey-after-end");
}

TEST(RunChecks, FindingsOfOneRuleAreCapped) {
  const Instance instance = test_instance();
  core::Run run = test_run();
  for (int i = 0; i < 50; ++i)
    run.events.push_back({3'000'000 + i, 9, EventKind::left_nest, kNan});
  const auto d = check(run, &instance);
  ASSERT_EQ(d.size(), static_cast<std::size_t>(kMaxFindingsPerRule) + 1);
  EXPECT_NE(d.back().message.find("40 more"), std::string::npos) << d.back().message;
}

TEST(RunChecks, Utf8Validation) {
  std::size_t bad = 0;
  EXPECT_TRUE(is_valid_utf8("plain ascii"));
  EXPECT_TRUE(is_valid_utf8("Mondada \xC3\xA9 \xE2\x82\xAC \xF0\x9F\x90\x9C"));
  EXPECT_FALSE(is_valid_utf8("\xC0\xAF", &bad));  // overlong "/"
  EXPECT_EQ(bad, 0u);
  EXPECT_FALSE(is_valid_utf8("ab\xED\xA0\x80", &bad));  // a UTF-16 surrogate
  EXPECT_EQ(bad, 2u);
  EXPECT_FALSE(is_valid_utf8("\xF4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(is_valid_utf8("\xE2\x82"));          // truncated
}

TEST(ImportAcceptance, ErrorsRejectWarningsRejectUnlessLenientNotesNever) {
  const Diagnostic error{Severity::error, {}, "x", "e"};
  const Diagnostic warning{Severity::warning, {}, "y", "w"};
  const Diagnostic note{Severity::note, {}, "sequence-gap", "n"};
  EXPECT_TRUE(accept_import({note, note}, false).accepted());
  EXPECT_FALSE(accept_import({warning}, false).accepted());
  EXPECT_TRUE(accept_import({warning, note}, true).accepted());
  EXPECT_FALSE(accept_import({error}, true).accepted());
  const auto a = accept_import({error, warning, note}, true);
  EXPECT_EQ(a.errors, 1);
  EXPECT_EQ(a.warnings, 1);
  EXPECT_EQ(a.notes, 1);
}

TEST(ImportAcceptance, SummaryCountsPerRuleAndNamesTheWorstFiles) {
  std::vector<Diagnostic> d;
  for (int i = 0; i < 3; ++i)
    d.push_back({Severity::warning, {"a.simlog", i + 1, 0}, "non-monotonic-time", "m"});
  d.push_back({Severity::warning, {"b.simlog", 1, 0}, "unknown-key", "m"});
  const auto lines = summarize_diagnostics(d, Severity::warning, 1);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "non-monotonic-time: 3");
  EXPECT_EQ(lines[1], "unknown-key: 1");
  EXPECT_EQ(lines[2], "  a.simlog: 3");
  EXPECT_EQ(lines[3], "  ... and 1 more file");
}

// Rules reported outside check_run/check_instance have their corruption tests elsewhere:
// load_inputs (tests/parsers/load_inputs_test.cpp) and RCX parsing (corruption_test.cpp).
TEST(RunChecks, ZzEveryRuleHasACorruptionTest) {
  const std::set<std::string> elsewhere = {
      "program-mismatch", "rcx-reused", "not-a-regular-file", "too-large", "path-invalid-utf8",
      "sequence-gap",     "log-full"};
  for (const SemanticRule& rule : semantic_rules()) {
    const std::string id(rule.id);
    EXPECT_TRUE(kTestedHere.contains(id) || elsewhere.contains(id)) << "no test for rule " << id;
  }
}

}  // namespace
}  // namespace preylab::core
