#include "core/model.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/table.hpp"

namespace preylab::core {

std::string Setup::key() const {
  // Shortest round-trip text of the probability ("0.01", not "0.010000").
  return std::to_string(colony_size) + "x" + number_text(prey_probability);
}

std::optional<Setup> Setup::from_key(const std::string& key) {
  const auto x = key.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= key.size())
    return std::nullopt;
  Setup setup;
  const char* first = key.data();
  auto r1 = std::from_chars(first, first + x, setup.colony_size);
  if (r1.ec != std::errc() || r1.ptr != first + x || setup.colony_size < 1)
    return std::nullopt;
  auto r2 = std::from_chars(first + x + 1, first + key.size(), setup.prey_probability);
  if (r2.ec != std::errc() || r2.ptr != first + key.size())
    return std::nullopt;
  if (!(setup.prey_probability > 0.0 && setup.prey_probability <= 1.0))
    return std::nullopt;
  return setup;
}

std::string to_string(ParameterKind kind) {
  return kind == ParameterKind::leave_probability_per_s ? "leave_probability_per_s" : "rest_time_s";
}

std::optional<ParameterKind> parameter_kind_from_string(const std::string& text) {
  if (text == "leave_probability_per_s")
    return ParameterKind::leave_probability_per_s;
  if (text == "rest_time_s")
    return ParameterKind::rest_time_s;
  return std::nullopt;
}

double rest_equivalent_s(ParameterKind kind, double parameter_value) {
  if (kind == ParameterKind::leave_probability_per_s) {
    return parameter_value > 0.0 ? 1.0 / parameter_value : std::numeric_limits<double>::infinity();
  }
  return parameter_value;
}

std::string to_string(RunSource source) {
  return source == RunSource::sim ? "sim" : "real";
}
std::string to_string(RunStatus status) {
  return status == RunStatus::valid ? "valid" : "discarded";
}

std::optional<RunSource> run_source_from_string(const std::string& text) {
  if (text == "sim")
    return RunSource::sim;
  if (text == "real")
    return RunSource::real;
  return std::nullopt;
}

std::optional<RunStatus> run_status_from_string(const std::string& text) {
  if (text == "valid")
    return RunStatus::valid;
  if (text == "discarded")
    return RunStatus::discarded;
  return std::nullopt;
}

namespace {
constexpr const char* kEventNames[] = {"left_nest", "prey_gripped", "prey_deposited",
                                       "gave_up",   "back_in_nest", "parameter"};
}

std::string to_string(EventKind kind) {
  return kEventNames[static_cast<int>(kind)];
}

std::optional<EventKind> event_kind_from_string(const std::string& text) {
  for (int i = 0; i < 6; ++i) {
    if (text == kEventNames[i])
      return static_cast<EventKind>(i);
  }
  return std::nullopt;
}

std::string run_key(const Run& run) {
  std::string key =
      to_string(run.source) + ":" + run.setup.key() + ":" + run.strategy + ":" + run.instance_id;
  if (run.source == RunSource::sim && run.seed)
    key += ":seed=" + std::to_string(*run.seed);
  return key;
}

}  // namespace preylab::core
