// libFuzzer target of the semantic layer (see CMakeLists.txt): parse -> validate -> write ->
// parse -> validate. The input is an instance file, a line "----", then a simulator log; when
// the instance part does not parse, a fixed instance is used. A log the parser accepts must be
// written back to a log that parses to the same run, and the semantic findings (rule and
// severity, in order) must not change across the round trip. check_run must never crash on
// any accepted run, whatever its times, robots, prey indices or parameter values; with every
// robot's records marked lost (an RCX download), no rule of a robot's trial may be an error,
// only the note that names it. check_instance runs on every instance, with prey positions.
#include <cstdlib>
#include <set>
#include <sstream>

#include "core/run_checks.hpp"
#include "parsers/formats.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

using namespace preylab;

core::Instance fallback_instance() {
  core::Instance instance;
  instance.id = "p0.01-s0001";
  instance.duration_ms = 3'600'000;
  instance.prey_probability = 0.01;
  for (int i = 0; i < 5; ++i)
    instance.prey.push_back(core::Prey{i * 60'000, 10.0, -5.0});
  instance.content_hash = parsers::instance_content_hash(instance);
  return instance;
}

std::string findings_of(const core::Run& run, const core::Instance& instance) {
  core::RunCheckContext context;
  context.instance = &instance;
  context.where = core::SourcePosition{"fuzz.simlog", 1, 0};
  std::string out;
  for (const auto& d : core::check_run(run, context))
    out += d.code + (d.severity == core::Severity::error ? "!" : "?") + "\n";
  return out;
}

// The rules of a robot's trial (docs/formats.md, "A robot's trial").
const std::set<std::string> kTrialRules = {
    "leave-while-out",        "grip-while-holding", "grip-outside-search", "deposit-without-grip",
    "give-up-outside-search", "back-without-leave", "back-mid-trial"};

void require_lost_records_explain(core::Run run, const core::Instance& instance) {
  for (core::Robot& robot : run.robots)
    robot.records_lost = true;
  core::RunCheckContext context;
  context.instance = &instance;
  for (const auto& d : core::check_run(run, context)) {
    if (kTrialRules.contains(d.code) && d.severity == core::Severity::error)
      std::abort();  // a trial rule that lost records would explain is reported as an error
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fuzz::as_text(data, size);
  const std::size_t separator = text.find("\n----\n");
  core::Instance instance = fallback_instance();
  std::string log = text;
  if (separator != std::string::npos) {
    std::istringstream in(text.substr(0, separator + 1));
    auto parsed = parsers::parse_instance(in, "fuzz.instance");
    if (parsed.ok())
      instance = *parsed;
    log = text.substr(separator + 6);
  }
  (void)core::check_instance(
      instance, core::SourcePosition{"fuzz.instance", 0, 0}, [](std::size_t index) {
        return core::SourcePosition{"fuzz.instance", static_cast<int>(index % 1000), 0};
      });
  std::istringstream in(log);
  auto first = parsers::parse_simlog(in, "fuzz.simlog");
  if (!first.ok())
    return 0;
  const std::string before = findings_of(*first, instance);
  require_lost_records_explain(*first, instance);
  std::stringstream out;
  parsers::write_simlog(out, *first);
  auto second = parsers::parse_simlog(out, "fuzz.simlog");
  if (!second.ok())
    std::abort();  // the writer's output is not accepted by its own parser
  if (findings_of(*second, instance) != before)
    std::abort();  // the round trip changed what the semantic layer finds
  return 0;
}
