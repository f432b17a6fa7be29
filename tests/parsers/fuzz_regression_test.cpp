// Hostile inputs of the kind libFuzzer produces (tests/fuzz/): every parser must return
// diagnostics, never crash, hang or accept them. Crashers found by fuzzing are pinned here,
// each test named after the bug.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "core/run_checks.hpp"
#include "parsers/formats.hpp"
#include "test_support.hpp"

namespace preylab::parsers {
namespace {

using namespace preylab::parsers::testing;

TEST(HostileInput, HugeNumbersOverflowIntoErrorsNotWraparound) {
  auto r = simlog_from(simlog_with_events("99999999999999999999 1 L\n", "end 1\n"));
  EXPECT_TRUE(has_error(r.diagnostics(), "bad-number"));
  auto i = instance_from(
      "# preylab-instance 1\nid x\nprey_probability 0.01\nduration_s 9223372036854775807\n"
      "prey_count 0\nprey\nend\n");
  EXPECT_TRUE(has_error(i.diagnostics(), "bad-number"));
}

TEST(HostileInput, NanAndInfinityAreNotNumbers) {
  auto r = simlog_from(simlog_with_events("0 1 P nan\n1 1 P inf\n2 1 P -inf\n", "end 3\n"));
  EXPECT_FALSE(r.ok());
  int bad = 0;
  for (const auto& d : r.diagnostics())
    bad += d.code == "bad-number";
  EXPECT_EQ(bad, 3);
}

TEST(HostileInput, AVeryLongLineWithoutNewlineIsHandled) {
  std::string text = "# preylab-simlog 1\nstrategy " + std::string(1 << 20, 'x');
  auto r = simlog_from(text);
  EXPECT_TRUE(has_error(r.diagnostics(), "truncated"));
  // The quoted text in messages is capped.
  for (const auto& d : r.diagnostics())
    EXPECT_LT(d.message.size(), 400u);
}

TEST(HostileInput, ManyBadLinesStopAfterTheErrorCap) {
  std::string events;
  for (int i = 0; i < 5000; ++i)
    events += "garbage line\n";
  auto r = simlog_from(simlog_with_events(events, "end 0\n"));
  EXPECT_FALSE(r.ok());
  EXPECT_LE(r.diagnostics().size(), 102u);
  EXPECT_TRUE(has_error(r.diagnostics(), "too-many-errors"));
}

TEST(HostileInput, NulBytesInsideAManifest) {
  auto r = manifest_from(std::string("format = \"preylab-lab-session\"\n\0\0version = 1\n", 46));
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.diagnostics().empty());
}

TEST(HostileInput, UnterminatedCsvQuote) {
  auto r = csv_from(
      "run_id,source,colony_size,prey_probability,strategy,parameter_kind,instance_id,seed,"
      "duration_s,t_ms,"
      "robot,event,value\n\"r1,sim,2\n");
  EXPECT_TRUE(has_error(r.diagnostics(), "garbled-line"));
}

}  // namespace
}  // namespace preylab::parsers

namespace preylab::parsers {
namespace {

using namespace preylab::parsers::testing;

// Found by fuzz_events_csv (crash-98498b56...): two runs with the same run key (same setup,
// strategy, instance and seed, other duration) were written under one run_id, so the written
// CSV merged them into one run and was rejected as inconsistent on re-reading.
TEST(FuzzRegression, EventsCsvWriterKeepsRunsWithTheSameKeyApart) {
  const std::string header =
      "run_id,source,colony_size,prey_probability,strategy,parameter_kind,instance_id,seed,"
      "duration_s,t_ms,"
      "robot,event,value\n";
  auto first =
      csv_from(header + "r0,sim,2,0.01,labella,NA,p0.01-s0001,1,3600,0,1,parameter,5.033\n" +
               "r1,sim,2,0.01,labella,NA,p0.01-s0001,1,0360,60,2,prey_gripped,4\n" +
               "r1b,sim,2,0.01,labella,NA,p0.01-s0001,1,0360,70,2,prey_deposited,4\n");
  ASSERT_TRUE(first.ok()) << all_messages(first.diagnostics());
  ASSERT_EQ(first->size(), 3u);
  std::stringstream written;
  write_events_csv(written, *first);
  auto second = csv_from(written.str());
  ASSERT_TRUE(second.ok()) << all_messages(second.diagnostics()) << written.str();
  ASSERT_EQ(second->size(), 3u);
  EXPECT_EQ((*second)[0].duration_ms, 3'600'000);
  EXPECT_EQ((*second)[1].duration_ms, 360'000);
  EXPECT_EQ((*second)[0].parameters.at("source_run_id"), "r0");
  EXPECT_EQ((*second)[2].parameters.at("source_run_id"), "r1b");

  // Runs without a source id but with equal keys get distinct ids too.
  auto runs = *first;
  for (auto& run : runs)
    run.parameters.clear();
  std::stringstream again;
  write_events_csv(again, runs);
  auto third = csv_from(again.str());
  ASSERT_TRUE(third.ok()) << all_messages(third.diagnostics()) << again.str();
  EXPECT_EQ(third->size(), 3u);
}

}  // namespace
}  // namespace preylab::parsers

namespace preylab::parsers {
namespace {

using namespace preylab::parsers::testing;

// Found by fuzz_events_csv (crash-50be2af4...): a lone CR inside an instance id was accepted,
// the writer turned it into a blank, and the written CSV was rejected. Ids now refuse control
// characters in every format.
// fuzz_instance: a coordinate of 8e64 cm was accepted (an out-of-arena warning) but written as
// "nan" because the fixed-notation buffer was too small, so the writer's output did not parse.
TEST(FuzzRegression, HugeCoordinateRoundTripsThroughTheInstanceWriter) {
  const std::string huge = "-8" + std::string(63, '0') + "12.1";
  auto first = instance_from(
      "# preylab-instance 1\nid p\nprey_probability 0.01\nduration_s 3600\n"
      "arena_diameter_cm 940\nprey_count 1\nprey\n98 35.2 " +
      huge + "\nend\n");
  ASSERT_TRUE(first.ok());
  EXPECT_TRUE(has_error(core::check_instance(*first, {"t.instance", 0, 0}), "prey-outside-arena"));
  std::stringstream out;
  write_instance(out, *first);
  EXPECT_EQ(out.str().find("nan"), std::string::npos) << out.str();
  auto second = instance_from(out.str());
  ASSERT_TRUE(second.ok()) << out.str();
  EXPECT_EQ(second->prey.front().y_cm, first->prey.front().y_cm);
}

TEST(FuzzRegression, ControlCharactersInIdsAreRejected) {
  const std::string header =
      "run_id,source,colony_size,prey_probability,strategy,parameter_kind,instance_id,seed,"
      "duration_s,t_ms,"
      "robot,event,value\n";
  auto csv =
      csv_from(header + "r0,sim,8,0.01,labella,NA,p0.01\rs0001,1,3600,0,1,parameter,0.033\n");
  EXPECT_TRUE(has_error(csv.diagnostics(), "bad-value")) << all_messages(csv.diagnostics());
  auto run_id = csv_from(header + "r\x01,sim,8,0.01,labella,NA,p0.01,1,3600,0,1,parameter,0.033\n");
  EXPECT_TRUE(has_error(run_id.diagnostics(), "bad-value"));
  auto simlog = simlog_from("# preylab-simlog 1\nstrategy lab\rella\n");
  EXPECT_TRUE(has_error(simlog.diagnostics(), "bad-value"));
  auto instance = instance_from(
      "# preylab-instance 1\nid p\x7f"
      "1\n");
  EXPECT_TRUE(has_error(instance.diagnostics(), "bad-value"));
}

}  // namespace
}  // namespace preylab::parsers
