// writer -> parser round trips of all five formats, including exact double round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "core/sha256.hpp"
#include "parsers/formats.hpp"
#include "test_support.hpp"

namespace preylab::parsers {
namespace {

using namespace preylab::parsers::testing;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

core::Instance sample_instance() {
  core::Instance instance;
  instance.id = "p0.01-s0007";
  instance.duration_ms = 3'600'000;
  instance.prey_probability = 0.01;
  instance.seed = 7;
  instance.arena_diameter_cm = 240.0;
  instance.nest_radius_cm = 30.0;
  instance.prey = {{12'000, 35.2, -80.1}, {40'000, -3.0, 100.0}, {40'000, 0.0, -60.5}};
  return instance;
}

core::Run sample_run() {
  core::Run run;
  run.strategy = "labella";
  run.parameter_kind = core::ParameterKind::leave_probability_per_s;
  run.setup = {2, 0.01};
  run.instance_id = "p0.01-s0007";
  run.instance_hash = instance_content_hash(sample_instance());
  run.seed = 123456789012345ULL;
  run.run_index = 3;
  run.duration_ms = 3'600'000;
  run.parameters = {{"simulator", "preylab-sim 0.1.0"}, {"speed_cm_s", "12.5 assumed"}};
  run.events = {{0, 1, core::EventKind::parameter, 0.033},
                {0, 2, core::EventKind::parameter, 0.033},
                {1'000, 1, core::EventKind::left_nest, kNaN},
                {61'000, 1, core::EventKind::prey_gripped, 2},
                {90'000, 1, core::EventKind::prey_deposited, 2},
                {90'000, 1, core::EventKind::parameter, 0.1 + 0.2},
                {229'000, 2, core::EventKind::gave_up, kNaN},
                {260'000, 2, core::EventKind::back_in_nest, kNaN}};
  return run;
}

void expect_same_events(const std::vector<core::Event>& a, const std::vector<core::Event>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t_ms, b[i].t_ms) << i;
    EXPECT_EQ(a[i].robot, b[i].robot) << i;
    EXPECT_EQ(a[i].kind, b[i].kind) << i;
    if (std::isnan(a[i].value)) {
      EXPECT_TRUE(std::isnan(b[i].value)) << i;
    } else {
      EXPECT_EQ(a[i].value, b[i].value) << i;  // exact: to_chars/from_chars round trip
    }
  }
}

TEST(InstanceRoundTrip, WriterOutputParsesBackToTheSameInstance) {
  const auto instance = sample_instance();
  std::stringstream text;
  write_instance(text, instance);
  auto parsed = instance_from(text.str());
  ASSERT_TRUE(parsed.ok()) << all_messages(parsed.diagnostics());
  EXPECT_TRUE(parsed.diagnostics().empty()) << all_messages(parsed.diagnostics());
  EXPECT_EQ(parsed->id, instance.id);
  EXPECT_EQ(parsed->duration_ms, instance.duration_ms);
  EXPECT_EQ(parsed->prey_probability, instance.prey_probability);
  EXPECT_EQ(parsed->seed, instance.seed);
  EXPECT_EQ(parsed->arena_diameter_cm, instance.arena_diameter_cm);
  EXPECT_EQ(parsed->nest_radius_cm, instance.nest_radius_cm);
  ASSERT_EQ(parsed->prey.size(), 3u);
  EXPECT_EQ(parsed->prey[0].appear_ms, 12'000);
  EXPECT_DOUBLE_EQ(parsed->prey[0].x_cm, 35.2);
  EXPECT_DOUBLE_EQ(parsed->prey[2].y_cm, -60.5);
  EXPECT_EQ(parsed->content_hash, instance_content_hash(instance));
}

TEST(InstanceContentHash, IsTheSha256OfTheCanonicalDurationAndPreyLines) {
  // Definition (docs/formats.md, "Content hash"): SHA-256 of "duration_s <s>\n" followed by
  // the prey lines exactly as write_instance prints them.
  const std::string canonical = "duration_s 3600\n12 35.2 -80.1\n40 -3.0 100.0\n40 0.0 -60.5\n";
  EXPECT_EQ(instance_content_hash(sample_instance()), core::sha256_hex(canonical));
  // Golden value from `printf 'duration_s 3600\n12 35.2 -80.1\n40 -3.0 100.0\n40 0.0 -60.5\n'
  // | sha256sum` (GNU coreutils), so a change of the canonical text cannot go unnoticed.
  EXPECT_EQ(instance_content_hash(sample_instance()),
            "12d321e335cfe088fe2a7ccaebcbabbbdc6572573a869e0ebda83cd651402e84");
}

TEST(InstanceContentHash, IgnoresIdCrlfAndBom) {
  std::stringstream text;
  write_instance(text, sample_instance());
  std::string crlf = "\xEF\xBB\xBF";
  for (char c : text.str())
    crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const auto pos = crlf.find("p0.01-s0007");
  crlf.replace(pos, 11, "renamed-id");
  auto parsed = instance_from(crlf);
  ASSERT_TRUE(parsed.ok()) << all_messages(parsed.diagnostics());
  EXPECT_EQ(parsed->id, "renamed-id");
  EXPECT_EQ(parsed->content_hash, instance_content_hash(sample_instance()));
}

TEST(SimlogRoundTrip, WriterOutputParsesBackToTheSameRun) {
  const auto run = sample_run();
  std::stringstream text;
  write_simlog(text, run);
  auto parsed = simlog_from(text.str());
  ASSERT_TRUE(parsed.ok()) << all_messages(parsed.diagnostics());
  EXPECT_TRUE(parsed.diagnostics().empty()) << all_messages(parsed.diagnostics());
  const auto& got = *parsed;
  EXPECT_EQ(got.source, core::RunSource::sim);
  EXPECT_EQ(got.strategy, run.strategy);
  EXPECT_EQ(got.parameter_kind, run.parameter_kind);
  EXPECT_EQ(got.setup, run.setup);
  EXPECT_EQ(got.instance_id, run.instance_id);
  EXPECT_EQ(got.instance_hash, run.instance_hash);
  EXPECT_EQ(got.seed, run.seed);
  EXPECT_EQ(got.run_index, run.run_index);
  EXPECT_EQ(got.duration_ms, run.duration_ms);
  EXPECT_EQ(got.status, core::RunStatus::valid);
  EXPECT_EQ(got.parameters, run.parameters);  // "12.5 assumed" kept verbatim
  EXPECT_EQ(got.id, core::run_key(got));
  ASSERT_EQ(got.robots.size(), 2u);
  EXPECT_EQ(got.robots[1].id, 2);
  expect_same_events(run.events, got.events);
}

TEST(SimlogRoundTrip, DiscardedRunKeepsItsReason) {
  auto run = sample_run();
  run.status = core::RunStatus::discarded;
  run.discard_reason = "simulator crashed at 1200 s";
  std::stringstream text;
  write_simlog(text, run);
  auto parsed = simlog_from(text.str());
  ASSERT_TRUE(parsed.ok()) << all_messages(parsed.diagnostics());
  EXPECT_EQ(parsed->status, core::RunStatus::discarded);
  EXPECT_EQ(parsed->discard_reason, run.discard_reason);
}

TEST(SimlogRoundTrip, ParameterValuesRoundTripBitForBit) {
  auto run = sample_run();
  run.events.clear();
  std::mt19937_64 rng(20050314);
  std::uniform_real_distribution<double> uniform(0.0015, 0.05);
  for (int i = 0; i < 2000; ++i) {
    const double value = i % 3 == 0   ? uniform(rng)
                         : i % 3 == 1 ? std::ldexp(uniform(rng), -40)
                                      : uniform(rng) * 1e6;
    run.events.push_back({i * 10, 1 + i % 2, core::EventKind::parameter, value});
  }
  run.events.push_back(
      {30'000, 1, core::EventKind::parameter, std::numeric_limits<double>::denorm_min()});
  run.events.push_back({30'000, 2, core::EventKind::parameter, std::numeric_limits<double>::max()});
  std::stringstream text;
  write_simlog(text, run);
  auto parsed = simlog_from(text.str());
  ASSERT_TRUE(parsed.ok()) << all_messages(parsed.diagnostics());
  expect_same_events(run.events, parsed->events);
}

TEST(RcxRoundTrip, WriterOutputParsesBackToTheSameDownload) {
  RcxDownload download;
  download.robot = 3;
  download.program = "labella";
  download.parameter_scale = 10000;
  download.records = {
      {1, 0, 6, 330}, {2, 1500, 1, 0}, {3, 60'000, 2, 0}, {4, 90'000, 3, 0}, {5, 91'000, 5, 0}};
  std::stringstream text;
  write_rcx(text, download);
  auto parsed = rcx_from(text.str());
  ASSERT_TRUE(parsed.ok()) << all_messages(parsed.diagnostics());
  EXPECT_TRUE(parsed.diagnostics().empty()) << all_messages(parsed.diagnostics());
  EXPECT_EQ(parsed->robot, 3);
  EXPECT_EQ(parsed->program, "labella");
  EXPECT_EQ(parsed->parameter_scale, 10000);
  EXPECT_FALSE(parsed->log_full);
  ASSERT_EQ(parsed->records.size(), download.records.size());
  for (std::size_t i = 0; i < download.records.size(); ++i) {
    EXPECT_EQ(parsed->records[i].sequence, download.records[i].sequence);
    EXPECT_EQ(parsed->records[i].t_ms, download.records[i].t_ms);
    EXPECT_EQ(parsed->records[i].code, download.records[i].code);
    EXPECT_EQ(parsed->records[i].value, download.records[i].value);
  }
  const auto events = parsed->events();
  ASSERT_EQ(events.size(), 5u);
  EXPECT_EQ(events[0].kind, core::EventKind::parameter);
  EXPECT_DOUBLE_EQ(events[0].value, 0.033);  // 330 / SCALE 10000
  EXPECT_EQ(events[0].robot, 3);
  EXPECT_EQ(events[2].kind, core::EventKind::prey_gripped);
  EXPECT_TRUE(std::isnan(events[2].value));  // real robots do not know prey indices
}

TEST(RcxRoundTrip, LostTailAndFullLogSurviveTheRoundTrip) {
  RcxDownload download;
  download.robot = 1;
  download.program = "li";
  download.parameter_scale = 10;
  download.log_full = true;
  download.logged_count = 4;
  download.records = {{1, 0, 6, 300}, {2, 10, 1, 0}};
  std::stringstream text;
  write_rcx(text, download);
  auto parsed = rcx_from(text.str());
  ASSERT_TRUE(parsed.ok()) << all_messages(parsed.diagnostics());
  EXPECT_TRUE(parsed->log_full);
  EXPECT_EQ(parsed->logged_count, 4);
  EXPECT_TRUE(has_note(parsed.diagnostics(), "log-full"));
  EXPECT_TRUE(has_note(parsed.diagnostics(), "sequence-gap"));  // records 3-4 lost
  EXPECT_DOUBLE_EQ(parsed->events()[0].value, 30.0);            // 300 / SCALE 10 seconds
}

TEST(ManifestRoundTrip, WriterOutputParsesBackToTheSameSession) {
  LabSession session;
  session.date = "2005-03-14";
  session.operator_name = "J. \"Doe\"\tlab";
  session.notes = "line one\nline two";
  session.emulated = true;
  LabRun run;
  run.setup = {4, 0.005};
  run.strategy = "alliance";
  run.parameter_kind = core::ParameterKind::rest_time_s;
  run.instance_file = "instances/p0.005-s0003.instance";
  run.duration_ms = 3'600'500;
  run.run_index = 2;
  run.status = core::RunStatus::discarded;
  run.discard_reason = "gripper jammed";
  run.notes = "re-run tomorrow";
  run.robots = {{1, "r1.rcx", 0}, {2, "r2.rcx", 0}, {3, "r3.rcx", 0}, {4, "r4.rcx", 0}};
  session.runs = {run, run};
  session.runs[1].parameter_kind.reset();
  session.runs[1].status = core::RunStatus::valid;
  session.runs[1].discard_reason.clear();
  std::stringstream text;
  write_manifest(text, session);
  auto parsed = manifest_from(text.str());
  ASSERT_TRUE(parsed.ok()) << all_messages(parsed.diagnostics()) << text.str();
  EXPECT_TRUE(parsed.diagnostics().empty()) << all_messages(parsed.diagnostics());
  const auto& got = *parsed;
  EXPECT_EQ(got.date, session.date);
  EXPECT_EQ(got.operator_name, session.operator_name);
  EXPECT_EQ(got.notes, session.notes);
  EXPECT_TRUE(got.emulated);
  ASSERT_EQ(got.runs.size(), 2u);
  EXPECT_EQ(got.runs[0].setup, run.setup);
  EXPECT_EQ(got.runs[0].strategy, "alliance");
  EXPECT_EQ(got.runs[0].parameter_kind, core::ParameterKind::rest_time_s);
  EXPECT_FALSE(got.runs[1].parameter_kind.has_value());
  EXPECT_EQ(got.runs[0].instance_file, run.instance_file);
  EXPECT_EQ(got.runs[0].duration_ms, 3'600'500);
  EXPECT_EQ(got.runs[0].run_index, 2);
  EXPECT_EQ(got.runs[0].status, core::RunStatus::discarded);
  EXPECT_EQ(got.runs[0].discard_reason, "gripper jammed");
  EXPECT_EQ(got.runs[0].notes, "re-run tomorrow");
  EXPECT_EQ(got.runs[1].status, core::RunStatus::valid);
  ASSERT_EQ(got.runs[0].robots.size(), 4u);
  EXPECT_EQ(got.runs[0].robots[3].robot, 4);
  EXPECT_EQ(got.runs[0].robots[3].file, "r4.rcx");
  EXPECT_GT(got.runs[0].robots[0].line, got.runs[0].line);  // toml++ source positions kept
}

TEST(EventsCsvRoundTrip, WriterOutputParsesBackToTheSameRuns) {
  auto first = sample_run();
  first.id = core::run_key(first);
  auto second = sample_run();
  second.strategy = "li";
  second.parameter_kind = core::ParameterKind::rest_time_s;
  second.seed.reset();
  second.source = core::RunSource::real;
  second.id = core::run_key(second);
  std::stringstream text;
  write_events_csv(text, {first, second});
  auto parsed = csv_from(text.str());
  ASSERT_TRUE(parsed.ok()) << all_messages(parsed.diagnostics());
  ASSERT_EQ(parsed->size(), 2u);
  const auto& a = (*parsed)[0];
  const auto& b = (*parsed)[1];
  EXPECT_EQ(a.id, first.id);
  EXPECT_EQ(a.setup, first.setup);
  EXPECT_EQ(a.seed, first.seed);
  EXPECT_EQ(a.duration_ms, first.duration_ms);
  EXPECT_EQ(b.strategy, "li");
  EXPECT_EQ(b.source, core::RunSource::real);
  EXPECT_FALSE(b.seed.has_value());
  EXPECT_TRUE(a.parameters.empty());  // run_id equals the run key: nothing extra to keep
  expect_same_events(first.events, a.events);
  expect_same_events(second.events, b.events);
}

}  // namespace
}  // namespace preylab::parsers
