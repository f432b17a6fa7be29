// core/model: setup keys, run keys, parameter kinds and their rest-time equivalents.
#include "core/model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/diagnostic.hpp"

namespace preylab {
namespace {
using namespace core;  // NOLINT(google-build-using-namespace)

TEST(SetupKey, PrintsColonySizeAndShortestProbability) {
  // The study's setups (docs/method.md §2): sizes 2, 4, 6; p = 0.005, 0.01, 0.02 per second.
  EXPECT_EQ((core::Setup{4, 0.01}.key()), "4x0.01");
  EXPECT_EQ((core::Setup{2, 0.005}.key()), "2x0.005");
  EXPECT_EQ((core::Setup{6, 0.02}.key()), "6x0.02");
  EXPECT_EQ((core::Setup{1, 1.0}.key()), "1x1");
}

TEST(SetupKey, FromKeyRoundTripsEveryStudySetup) {
  for (int size : {2, 4, 6}) {
    for (double p : {0.005, 0.01, 0.02}) {
      const core::Setup setup{size, p};
      const auto parsed = core::Setup::from_key(setup.key());
      ASSERT_TRUE(parsed.has_value()) << setup.key();
      EXPECT_EQ(*parsed, setup);
    }
  }
}

TEST(SetupKey, FromKeyRejectsMalformedText) {
  for (const char* bad : {"", "x", "x0.01", "4x", "0x0.01", "-2x0.01", "4x0", "4x1.5", "4x-0.1",
                          "4.5x0.01", "4x0.01abc", " 4x0.01", "4X0.01", "4x0,01"}) {
    EXPECT_FALSE(core::Setup::from_key(bad).has_value()) << bad;
  }
  EXPECT_TRUE(core::Setup::from_key("4x1").has_value());  // p = 1 is allowed: (0, 1]
}

TEST(RunKey, SimRunsCarryTheSeedRealRunsDoNot) {
  core::Run sim;
  sim.source = RunSource::sim;
  sim.setup = {4, 0.01};
  sim.strategy = "labella";
  sim.instance_id = "p0.01-s0007";
  sim.seed = 7;
  EXPECT_EQ(run_key(sim), "sim:4x0.01:labella:p0.01-s0007:seed=7");
  sim.seed.reset();
  EXPECT_EQ(run_key(sim), "sim:4x0.01:labella:p0.01-s0007");

  core::Run real;
  real.source = RunSource::real;
  real.setup = {4, 0.005};
  real.strategy = "li";
  real.instance_id = "p0.005-s0001";
  real.seed = 3;  // ignored: a real run is identified by setup, strategy and instance
  EXPECT_EQ(run_key(real), "real:4x0.005:li:p0.005-s0001");
}

TEST(RestEquivalent, LeaveProbabilityIsInvertedRestTimeIsIdentity) {
  // docs/method.md §5.1: 1/0.0015 = 667 s, 1/0.05 = 20 s.
  EXPECT_NEAR(rest_equivalent_s(ParameterKind::leave_probability_per_s, 0.0015), 666.6666666666666,
              1e-9);
  EXPECT_DOUBLE_EQ(rest_equivalent_s(ParameterKind::leave_probability_per_s, 0.05), 20.0);
  // §5.2/5.3: task_time and WINT are already seconds.
  EXPECT_DOUBLE_EQ(rest_equivalent_s(ParameterKind::rest_time_s, 228.0), 228.0);
  EXPECT_TRUE(std::isinf(rest_equivalent_s(ParameterKind::leave_probability_per_s, 0.0)));
}

TEST(EnumText, EveryValueRoundTripsAndUnknownTextIsRejected) {
  for (auto kind : {ParameterKind::leave_probability_per_s, ParameterKind::rest_time_s}) {
    EXPECT_EQ(parameter_kind_from_string(to_string(kind)), kind);
  }
  EXPECT_EQ(to_string(ParameterKind::leave_probability_per_s), "leave_probability_per_s");
  EXPECT_FALSE(parameter_kind_from_string("rest_time").has_value());
  EXPECT_EQ(run_source_from_string("real"), RunSource::real);
  EXPECT_EQ(to_string(RunSource::sim), "sim");
  EXPECT_FALSE(run_source_from_string("Sim").has_value());
  EXPECT_EQ(run_status_from_string(to_string(RunStatus::discarded)), RunStatus::discarded);
  EXPECT_FALSE(run_status_from_string("").has_value());
  const char* names[] = {"left_nest", "prey_gripped", "prey_deposited",
                         "gave_up",   "back_in_nest", "parameter"};
  for (int i = 0; i < 6; ++i) {
    const auto kind = static_cast<EventKind>(i);
    EXPECT_EQ(to_string(kind), names[i]);
    EXPECT_EQ(event_kind_from_string(names[i]), kind);
  }
  EXPECT_FALSE(event_kind_from_string("deposited").has_value());
}

TEST(DiagnosticText, NamesFileLineColumnSeverityAndCode) {
  Diagnostic d{Severity::error, {"logs/a.log", 12, 5}, "truncated", "file ends inside a record"};
  EXPECT_EQ(d.to_string(), "logs/a.log:12:5: error: file ends inside a record [truncated]");
  d.severity = Severity::warning;
  d.where.column = 0;
  EXPECT_EQ(d.to_string(), "logs/a.log:12: warning: file ends inside a record [truncated]");
  EXPECT_TRUE(has_errors({Diagnostic{}, d}));
  EXPECT_FALSE(has_errors({d}));
}

TEST(ExpectedResult, ValueTravelsWithItsWarningsAndAFailureWithItsErrors) {
  const Diagnostic warning{Severity::warning, {"a.log", 3, 0}, "non-monotonic-time", "earlier"};
  const Diagnostic error{Severity::error, {"a.log", 7, 2}, "bad-number", "expected an integer"};
  Expected<int> value(42, {warning});
  ASSERT_TRUE(value.ok());
  EXPECT_EQ(*value, 42);
  ASSERT_EQ(value.diagnostics().size(), 1u);
  EXPECT_EQ(value.diagnostics()[0].code, "non-monotonic-time");
  EXPECT_TRUE(value.errors().empty());

  Expected<int> failed(std::vector<Diagnostic>{warning, error});
  EXPECT_FALSE(failed.ok());
  ASSERT_EQ(failed.errors().size(), 2u);  // warnings stay with the errors, in file order
  EXPECT_EQ(failed.errors()[1].where.line, 7);
  EXPECT_THROW((void)failed.value(), std::bad_optional_access);

  // Broken contracts: a failure without an error, a value with one.
  const auto failure_without_error = [&] {
    return Expected<int>(std::vector<Diagnostic>{warning});
  };
  const auto value_with_error = [&] { return Expected<int>(1, {error}); };
  EXPECT_THROW((void)failure_without_error(), std::logic_error);
  EXPECT_THROW((void)value_with_error(), std::logic_error);
  EXPECT_EQ(Expected<int>::failure(warning).errors()[0].severity, Severity::error);
}

}  // namespace
}  // namespace preylab
