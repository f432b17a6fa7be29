// detect_format: by content only, after an optional BOM and blank lines.
#include <gtest/gtest.h>

#include "parsers/formats.hpp"

namespace preylab::parsers {
namespace {

TEST(DetectFormat, RecognisesEachFormatByItsFirstLine) {
  EXPECT_EQ(detect_format("# preylab-instance 1\nid x\n"), FileFormat::instance);
  EXPECT_EQ(detect_format("# preylab-simlog 1\n"), FileFormat::simlog);
  EXPECT_EQ(detect_format("RCXLOG 1\nROBOT 1\n"), FileFormat::rcx);
  EXPECT_EQ(detect_format("format = \"preylab-lab-session\"\nversion = 1\n"), FileFormat::manifest);
  EXPECT_EQ(detect_format("run_id,source,colony_size,prey_probability,strategy\n"),
            FileFormat::events_csv);
}

TEST(DetectFormat, SkipsBomBlankLinesAndCrlf) {
  EXPECT_EQ(detect_format("\xEF\xBB\xBF\r\n\r\n# preylab-simlog 1\r\n"), FileFormat::simlog);
  EXPECT_EQ(detect_format("\n  \nRCXLOG 1\r\n"), FileFormat::rcx);
}

TEST(DetectFormat, ManifestMayStartWithTomlComments) {
  EXPECT_EQ(detect_format("# lab session of 14 March\n\nformat='preylab-lab-session' # v1\n"),
            FileFormat::manifest);
  EXPECT_EQ(detect_format("# a comment\nsomething = 1\n"), FileFormat::unknown);
}

TEST(DetectFormat, RejectsJunkEmptyAndLookAlikes) {
  EXPECT_EQ(detect_format(""), FileFormat::unknown);
  EXPECT_EQ(detect_format("\n\n"), FileFormat::unknown);
  EXPECT_EQ(detect_format(std::string("\x00\x01\x02\xff", 4)), FileFormat::unknown);
  EXPECT_EQ(detect_format("RCXLOGGER 1\n"), FileFormat::unknown);
  EXPECT_EQ(detect_format("# preylab-simlogs 1\n"), FileFormat::unknown);
  EXPECT_EQ(detect_format("t_ms,robot,event\n"), FileFormat::unknown);
}

TEST(DetectFormat, NamesMatchTheSourceFileFormats) {
  // core::SourceFile::format documents these names.
  EXPECT_EQ(to_string(FileFormat::instance), "instance");
  EXPECT_EQ(to_string(FileFormat::simlog), "simlog");
  EXPECT_EQ(to_string(FileFormat::rcx), "rcx");
  EXPECT_EQ(to_string(FileFormat::manifest), "manifest");
  EXPECT_EQ(to_string(FileFormat::events_csv), "events-csv");
}

TEST(DefaultParameterKind, BuiltInStrategies) {
  // docs/method.md §5: Labella learns P_l (per second); ALLIANCE task_time and Li WINT are seconds.
  EXPECT_EQ(default_parameter_kind("labella"), core::ParameterKind::leave_probability_per_s);
  EXPECT_EQ(default_parameter_kind("alliance"), core::ParameterKind::rest_time_s);
  EXPECT_EQ(default_parameter_kind("li"), core::ParameterKind::rest_time_s);
  EXPECT_FALSE(default_parameter_kind("my-new-strategy").has_value());
}

}  // namespace
}  // namespace preylab::parsers
