// Every corruption kind of docs/formats.md on small hand-written inputs: the right error or
// warning code at the right file:line:column.
#include <gtest/gtest.h>

#include <sstream>

#include "core/run_checks.hpp"
#include "parsers/formats.hpp"
#include "test_support.hpp"

namespace preylab::parsers {
namespace {

using namespace preylab::parsers::testing;

// ---- Simulator log -------------------------------------------------------------------------

TEST(SimlogCorruption, MissingEndIsATruncatedError) {
  auto r = simlog_from(simlog_with_events("0 1 L\n1000 1 B\n", ""));
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics(), "truncated")) << all_messages(r.diagnostics());
}

TEST(SimlogCorruption, CutInTheHeaderIsATruncatedError) {
  auto r = simlog_from("# preylab-simlog 1\nstrategy labella\ncolony_si");
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics(), "truncated"));
}

TEST(SimlogCorruption, GarbledTimeNamesLineColumnAndTheText) {
  auto r = simlog_from(simlog_with_events("0 1 L\n12a 1 B\n", "end 2\n"), "run7.simlog");
  EXPECT_FALSE(r.ok());
  const auto* d = find_diagnostic(r.diagnostics(), "bad-number");
  ASSERT_NE(d, nullptr) << all_messages(r.diagnostics());
  // Line 13: 11 header lines (magic .. "events"), then "0 1 L", then the garbled line.
  EXPECT_EQ(d->to_string(),
            "run7.simlog:13:1: error: expected an integer time in ms, found \"12a\" [bad-number]");
}

TEST(SimlogCorruption, RobotOutsideTheColonyIsAnError) {
  auto r = simlog_from(simlog_with_events("0 3 L\n", "end 1\n"));
  EXPECT_TRUE(has_error(r.diagnostics(), "bad-robot"));
  const auto* d = find_diagnostic(r.diagnostics(), "bad-robot");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->where.column, 3);
}

TEST(SimlogCorruption, UnknownEventCodeAndMissingParameterValueAreErrors) {
  auto r = simlog_from(simlog_with_events("0 1 X\n5 1 P\n", "end 2\n"));
  EXPECT_TRUE(has_error(r.diagnostics(), "bad-event-code"));
  EXPECT_TRUE(has_error(r.diagnostics(), "bad-number"));
}

TEST(SimlogCorruption, NonMonotonicTimeIsAWarningKeptInTheRun) {
  auto r = simlog_from(simlog_with_events("0 1 L\n5000 1 G 0\n4000 2 L\n", "end 3\n"));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  ASSERT_TRUE(has_warning(r.diagnostics(), "non-monotonic-time"));
  EXPECT_EQ(find_diagnostic(r.diagnostics(), "non-monotonic-time")->where.line, 14);
  ASSERT_EQ(r->warnings.size(), 1u);
  EXPECT_EQ(r->warnings[0].code, "non-monotonic-time");
  // Events are sorted by (t_ms, robot) on import.
  EXPECT_EQ(r->events[1].t_ms, 4000);
}

TEST(SimlogCorruption, EventCountMismatchIsAnError) {
  auto r = simlog_from(simlog_with_events("0 1 L\n", "end 2\n"));
  EXPECT_TRUE(has_error(r.diagnostics(), "count-mismatch"));
}

TEST(SimlogCorruption, MissingRequiredHeaderKeyIsAnError) {
  auto r = simlog_from("# preylab-simlog 1\nstrategy labella\ncolony_size 2\nevents\nend 0\n");
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics(), "missing-key"));
}

TEST(SimlogCorruption, UnsupportedVersionIsAnError) {
  auto r = simlog_from("# preylab-simlog 2\n");
  EXPECT_TRUE(has_error(r.diagnostics(), "unsupported-version"));
}

TEST(SimlogCorruption, EmptyInputIsAnError) {
  EXPECT_TRUE(has_error(simlog_from("").diagnostics(), "empty-file"));
  EXPECT_TRUE(has_error(simlog_from("\n  \n").diagnostics(), "empty-file"));
}

TEST(SimlogCorruption, CrlfAndBomAreAccepted) {
  std::string text = "\xEF\xBB\xBF";
  for (char c : simlog_with_events("0 1 L\n1000 1 B\n", "end 2\n")) {
    text += c == '\n' ? std::string("\r\n") : std::string(1, c);
  }
  auto r = simlog_from(text);
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->events.size(), 2u);
  EXPECT_EQ(r->strategy, "labella");
}

TEST(SimlogCorruption, ProgressCallbackCanCancel) {
  std::istringstream in(simlog_with_events("0 1 L\n", "end 1\n"));
  auto r = parse_simlog(in, "x.simlog", [](std::uint64_t) { return false; });
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics(), "cancelled"));
}

// ---- RCX download --------------------------------------------------------------------------

TEST(RcxCorruption, SequenceGapNamesTheMissingRecords) {
  auto r = rcx_from(rcx_with_records("1 0 6 330\n2 10 1 0\n5 20 5 0\n", "END 5 OK\n"));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  const auto* gap = find_diagnostic(r.diagnostics(), "sequence-gap");
  ASSERT_NE(gap, nullptr);
  EXPECT_EQ(gap->where.line, 7);
  EXPECT_NE(gap->message.find("3-4"), std::string::npos) << gap->message;
}

TEST(RcxCorruption, GarbledRecordNamesFileLineColumn) {
  auto r = rcx_from(rcx_with_records("1 0 6 330\n2 12a 1 0\n", "END 2 OK\n"), "robot3.rcx");
  EXPECT_FALSE(r.ok());
  const auto* d = find_diagnostic(r.diagnostics(), "bad-number");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->to_string(),
            "robot3.rcx:6:3: error: expected an integer time in ms, found \"12a\" [bad-number]");
  EXPECT_FALSE(has_note(r.diagnostics(), "sequence-gap"));  // the garbled record is not "lost"
}

TEST(RcxCorruption, MissingEndIsATruncatedError) {
  auto r = rcx_from(rcx_with_records("1 0 6 330\n2 10 1 0\n", ""));
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics(), "truncated"));
}

TEST(RcxCorruption, UnknownCodeIsAWarningAndTheRecordIsSkipped) {
  auto r = rcx_from(rcx_with_records("1 0 6 330\n2 10 9 0\n3 20 1 0\n", "END 3 OK\n"));
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_TRUE(has_warning(r.diagnostics(), "unknown-event-code"));
  EXPECT_EQ(r->records.size(), 2u);
  EXPECT_EQ(find_diagnostic(r.diagnostics(), "unknown-event-code")->where.column, 6);
}

TEST(RcxCorruption, LogFullIsANote) {
  auto r = rcx_from(rcx_with_records("1 0 6 330\n", "END 1 FULL\n"));
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->log_full);
  EXPECT_TRUE(has_note(r.diagnostics(), "log-full"));
}

TEST(RcxCorruption, NonMonotonicTimeIsAWarning) {
  auto r = rcx_from(rcx_with_records("1 500 1 0\n2 100 5 0\n", "END 2 OK\n"));
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(has_warning(r.diagnostics(), "non-monotonic-time"));
}

TEST(RcxCorruption, CountBelowTheLastSequenceIsAnError) {
  auto r = rcx_from(rcx_with_records("1 0 6 330\n2 10 1 0\n3 20 5 0\n", "END 2 OK\n"));
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics(), "count-mismatch"));
}

TEST(RcxCorruption, RepeatedSequenceIsAnError) {
  auto r = rcx_from(rcx_with_records("1 0 6 330\n1 10 1 0\n", "END 2 OK\n"));
  EXPECT_TRUE(has_error(r.diagnostics(), "bad-sequence"));
}

TEST(RcxCorruption, MissingHeaderIsAnError) {
  auto r = rcx_from("RCXLOG 1\nROBOT 3\n1 0 6 330\nEND 1 OK\n");
  EXPECT_TRUE(has_error(r.diagnostics(), "missing-key"));
}

TEST(RcxCorruption, CrlfAndBomAreAccepted) {
  auto r = rcx_from(
      "\xEF\xBB\xBFRCXLOG 1\r\nROBOT 3\r\nPROGRAM labella\r\nSCALE 10000\r\n1 0 6 330\r\nEND 1 "
      "OK\r\n");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->robot, 3);
  EXPECT_EQ(r->program, "labella");
}

TEST(RcxCorruption, BinaryJunkIsUnknownFormat) {
  const std::string junk("\x00\x01\xff\xfe garbage\x7f", 14);
  auto r = rcx_from(junk);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics(), "unknown-format"));
  EXPECT_NE(find_diagnostic(r.diagnostics(), "unknown-format")->message.find("\\x00"),
            std::string::npos);
}

// ---- Instance ------------------------------------------------------------------------------

const std::string kInstanceHead =
    "# preylab-instance 1\nid p0.01-s0001\nprey_probability 0.01\nduration_s 3600\n";

TEST(InstanceCorruption, PreyCountMustMatch) {
  auto r = instance_from(kInstanceHead + "prey_count 3\nprey\n12 1.0 2.0\nend\n");
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics(), "count-mismatch"));
  EXPECT_EQ(find_diagnostic(r.diagnostics(), "count-mismatch")->where.line, 5);
}

TEST(InstanceCorruption, MissingEndIsTruncated) {
  auto r = instance_from(kInstanceHead + "prey_count 1\nprey\n12 1.0 2.0\n");
  EXPECT_TRUE(has_error(r.diagnostics(), "truncated"));
}

TEST(InstanceCorruption, GarbledPreyLine) {
  auto r = instance_from(kInstanceHead + "prey_count 1\nprey\n12 1.0\nend\n");
  const auto* d = find_diagnostic(r.diagnostics(), "bad-number");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->where.line, 7);
  EXPECT_NE(d->message.find("y position"), std::string::npos);
}

TEST(InstanceCorruption, UnsortedPreyWarnAndAreSorted) {
  auto r = instance_from(kInstanceHead + "prey_count 2\nprey\n40 1.0 2.0\n12 3.0 4.0\nend\n");
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(has_warning(r.diagnostics(), "non-monotonic-time"));
  EXPECT_EQ(r->prey[0].appear_ms, 12'000);
}

TEST(InstanceCorruption, MissingHeaderKey) {
  auto r = instance_from("# preylab-instance 1\nid x\nprey\nend\n");
  EXPECT_TRUE(has_error(r.diagnostics(), "missing-key"));
}

// Positions are a semantic rule (core::check_instance, prey-outside-arena), the same for an
// instance from any source; the reader only reads them.
TEST(InstanceCorruption, PreyOutsideTheArenaIsReadAndRefusedByTheRule) {
  auto r = instance_from(kInstanceHead +
                         "arena_diameter_cm 240\nprey_count 1\nprey\n12 200.0 0.0\nend\n");
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r.diagnostics().empty()) << all_messages(r.diagnostics());
  EXPECT_TRUE(has_error(core::check_instance(*r, {"t.instance", 0, 0}), "prey-outside-arena"));
}

// ---- Manifest ------------------------------------------------------------------------------

const std::string kManifestHead =
    "format = \"preylab-lab-session\"\nversion = 1\ndate = 2005-03-14\noperator = \"x\"\nemulated "
    "= true\n";

TEST(ManifestCorruption, TomlSyntaxErrorCarriesItsPosition) {
  auto r = manifest_from(kManifestHead + "[[runs]]\ncolony_size = = 4\n");
  EXPECT_FALSE(r.ok());
  const auto* d = find_diagnostic(r.diagnostics(), "bad-toml");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->where.line, 7);
}

TEST(ManifestCorruption, MissingRunKeysAreReportedAtTheRunTable) {
  auto r = manifest_from(kManifestHead + "[[runs]]\ncolony_size = 4\n");
  EXPECT_FALSE(r.ok());
  const auto* d = find_diagnostic(r.diagnostics(), "missing-key");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->where.line, 6);
}

TEST(ManifestCorruption, WrongFormatAndVersion) {
  auto r =
      manifest_from("format = \"something-else\"\nversion = 2\ndate = \"x\"\noperator = \"y\"\n");
  EXPECT_TRUE(has_error(r.diagnostics(), "unknown-format"));
  EXPECT_TRUE(has_error(r.diagnostics(), "unsupported-version"));
}

TEST(ManifestCorruption, TomlDateBecomesIsoText) {
  auto r =
      manifest_from(kManifestHead +
                    "[[runs]]\ncolony_size = 1\nprey_probability = 0.01\nstrategy = \"li\"\n"
                    "instance = \"i\"\nduration_s = 3600\n[[runs.robots]]\nid = 1\nfile = \"r\"\n");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->date, "2005-03-14");
}

TEST(ManifestCorruption, UnknownKeyWarns) {
  auto r =
      manifest_from(kManifestHead + "colour = \"blue\"\n" +
                    "[[runs]]\ncolony_size = 1\nprey_probability = 0.01\nstrategy = \"li\"\n"
                    "instance = \"i\"\nduration_s = 3600\n[[runs.robots]]\nid = 1\nfile = \"r\"\n");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_TRUE(has_warning(r.diagnostics(), "unknown-key"));
}

// ---- Event CSV -----------------------------------------------------------------------------

const std::string kCsvHeader =
    "run_id,source,colony_size,prey_probability,strategy,parameter_kind,instance_id,seed,duration_"
    "s,t_ms,"
    "robot,event,value\n";

TEST(EventsCsvCorruption, MetadataMustBeConstantWithinARun) {
  auto r = csv_from(kCsvHeader + "r1,sim,2,0.01,labella,NA,i1,1,3600,0,1,left_nest,NA\n" +
                    "r1,sim,2,0.02,labella,NA,i1,1,3600,10,1,back_in_nest,\n");
  EXPECT_TRUE(has_error(r.diagnostics(), "inconsistent-run"));
}

TEST(EventsCsvCorruption, RunsMustBeGrouped) {
  auto r = csv_from(kCsvHeader + "r1,sim,2,0.01,labella,NA,i1,1,3600,0,1,left_nest,NA\n" +
                    "r2,sim,2,0.01,labella,NA,i1,2,3600,0,1,left_nest,NA\n" +
                    "r1,sim,2,0.01,labella,NA,i1,1,3600,10,1,back_in_nest,NA\n");
  EXPECT_TRUE(has_error(r.diagnostics(), "run-not-grouped"));
  EXPECT_EQ(find_diagnostic(r.diagnostics(), "run-not-grouped")->where.line, 4);
}

TEST(EventsCsvCorruption, WrongColumnCountAndBadEvent) {
  auto r = csv_from(kCsvHeader + "r1,sim,2,0.01\n" +
                    "r1,sim,2,0.01,labella,NA,i1,1,3600,0,1,flew_away,NA\n");
  EXPECT_TRUE(has_error(r.diagnostics(), "garbled-line"));
  EXPECT_TRUE(has_error(r.diagnostics(), "bad-event-code"));
}

TEST(EventsCsvCorruption, QuotedFieldsAndSourceRunIdKept) {
  auto r =
      csv_from(kCsvHeader + "\"run, one\",sim,2,0.01,labella,NA,i1,1,3600,0,1,parameter,0.033\n");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_EQ(r->at(0).parameters.at("source_run_id"), "run, one");
  EXPECT_EQ(r->at(0).parameter_kind, core::ParameterKind::leave_probability_per_s);
}

TEST(EventsCsvCorruption, NonMonotonicTimeWarnsAndIsKeptInTheRun) {
  auto r = csv_from(kCsvHeader + "r1,sim,2,0.01,labella,NA,i1,1,3600,100,1,left_nest,NA\n" +
                    "r1,sim,2,0.01,labella,NA,i1,1,3600,50,2,left_nest,NA\n");
  ASSERT_TRUE(r.ok()) << all_messages(r.diagnostics());
  EXPECT_TRUE(has_warning(r.diagnostics(), "non-monotonic-time"));
  EXPECT_EQ(r->at(0).warnings.size(), 1u);
}

}  // namespace
}  // namespace preylab::parsers
