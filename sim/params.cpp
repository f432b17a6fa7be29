#include "sim/params.hpp"

#include "core/table.hpp"

#include <toml++/toml.h>
#include <charconv>
#include <fstream>
#include <sstream>

namespace preylab::sim {

const std::vector<ParameterInfo>& parameter_table() {
  using W = WorldParams;
  static const std::vector<ParameterInfo> table = {
      {"arena_radius_cm", "cm", "world", true, &W::arena_radius_cm, "arena radius (240 cm across)"},
      {"nest_radius_cm", "cm", "world", false, &W::nest_radius_cm, "radius of the nest region"},
      {"deposit_radius_cm", "cm", "world", false, &W::deposit_radius_cm,
       "a carried prey is dropped when the robot is this close to the light"},
      {"prey_wall_clearance_cm", "cm", "world", false, &W::prey_wall_clearance_cm,
       "prey never appear closer to the wall"},
      {"prey_nest_clearance_cm", "cm", "world", false, &W::prey_nest_clearance_cm,
       "prey appear at least this far outside the nest border"},
      {"prey_radius_cm", "cm", "world", false, &W::prey_radius_cm, "prey cylinder radius"},
      {"nest_jam_area_fraction", "1", "world", false, &W::nest_jam_area_fraction,
       "share of the nest's area covered by parked robots at which moving through it stops"},
      {"nest_push_speed_fraction", "1", "world", false, &W::nest_push_speed_fraction,
       "share of the free speed a robot keeps while pushing through a jammed nest"},
      {"robot_radius_cm", "cm", "robot", false, &W::robot_radius_cm, "robot bounding circle"},
      {"search_speed_cm_s", "cm/s", "robot", false, &W::search_speed_cm_s,
       "speed while searching or returning empty"},
      {"carry_speed_cm_s", "cm/s", "robot", false, &W::carry_speed_cm_s,
       "speed while carrying a prey"},
      {"turn_rate_deg_s", "deg/s", "robot", false, &W::turn_rate_deg_s, "turning on the spot"},
      {"speed_noise", "1", "robot", false, &W::speed_noise,
       "relative std dev of the speed, drawn per trial"},
      {"explore_turn_rate_per_s", "1/s", "robot", false, &W::explore_turn_rate_per_s,
       "rate of random heading changes while exploring"},
      {"explore_turn_max_deg", "deg", "robot", false, &W::explore_turn_max_deg,
       "largest random heading change"},
      {"avoid_reverse_s", "s", "robot", false, &W::avoid_reverse_s, "backing off after a bump"},
      {"avoid_turn_min_deg", "deg", "robot", false, &W::avoid_turn_min_deg,
       "smallest turn after backing off"},
      {"avoid_turn_max_deg", "deg", "robot", false, &W::avoid_turn_max_deg,
       "largest turn after backing off"},
      {"prey_sensor_range_cm", "cm", "sensors", false, &W::prey_sensor_range_cm,
       "front light sensor range (from the robot's front)"},
      {"prey_sensor_half_angle_deg", "deg", "sensors", false, &W::prey_sensor_half_angle_deg,
       "front light sensor half cone"},
      {"prey_sensor_miss", "1", "sensors", false, &W::prey_sensor_miss,
       "probability that one reading misses a visible prey"},
      {"gripper_half_width_cm", "cm", "sensors", false, &W::gripper_half_width_cm,
       "largest lateral offset of a prey that still ends between the arms"},
      {"gripper_close_s", "s", "sensors", false, &W::gripper_close_s, "gripper closing delay"},
      {"gripper_open_s", "s", "sensors", false, &W::gripper_open_s, "gripper opening delay"},
      {"nest_light_noise_deg", "deg", "sensors", false, &W::nest_light_noise_deg,
       "std dev of the back light sensor's bearing to the nest"},
      {"signal_tune_s", "s", "sensors", false, &W::signal_tune_s,
       "the robot stops while playing its leave, success or give-up tune"},
      {"control_step_ms", "ms", "controller", true, &W::control_step_ms, "control period"},
      {"search_timeout_s", "s", "controller", true, &W::search_timeout_s,
       "search time limit before giving up"},
      {"physics_substeps", "1", "controller", false, &W::physics_substeps,
       "motion/collision substeps per control step"},
      {"lost_record_probability", "1", "lab", false, &W::lost_record_probability,
       "lab profile: probability a record is lost in the IR download"},
      {"discard_run_probability", "1", "lab", false, &W::discard_run_probability,
       "lab profile: probability a run is halted by a hardware failure (kept as discarded)"},
  };
  return table;
}

std::string format_number(double value) {
  return core::number_text(value);
}

namespace {
core::Diagnostic params_error(const std::string& file, int line, int column, std::string code,
                              std::string message) {
  return core::Diagnostic{core::Severity::error, core::SourcePosition{file, line, column},
                          std::move(code), std::move(message)};
}
}  // namespace

core::Expected<LoadedParams> parse_params_toml(const std::string& text,
                                               const std::string& file_name,
                                               const WorldParams& base) {
  toml::table root;
  try {
    root = toml::parse(text, file_name);
  } catch (const toml::parse_error& e) {
    return core::Expected<LoadedParams>::failure(params_error(
        file_name, static_cast<int>(e.source().begin.line),
        static_cast<int>(e.source().begin.column), "toml-syntax", std::string(e.description())));
  }
  LoadedParams loaded;
  loaded.params = base;
  loaded.profile = root["profile"].value_or(std::string("default"));
  loaded.version = root["version"].value_or(std::string());
  std::vector<core::Diagnostic> errors;
  for (auto&& [key, node] : root) {
    const std::string section(key.str());
    if (section == "profile" || section == "version")
      continue;
    const toml::table* table = node.as_table();
    if (table == nullptr) {
      errors.push_back(params_error(file_name, static_cast<int>(node.source().begin.line), 1,
                                    "unknown-key", "unexpected top-level key '" + section + "'"));
      continue;
    }
    for (auto&& [name_key, value_node] : *table) {
      const std::string name(name_key.str());
      const int line = static_cast<int>(value_node.source().begin.line);
      const ParameterInfo* info = nullptr;
      for (const ParameterInfo& row : parameter_table()) {
        if (name == row.name && section == row.section)
          info = &row;
      }
      if (info == nullptr) {
        errors.push_back(params_error(
            file_name, line, 1, "unknown-key",
            std::string("unknown parameter [").append(section).append("] ").append(name)));
        continue;
      }
      const std::optional<double> value = value_node.value<double>();
      if (!value) {
        errors.push_back(params_error(file_name, line, 1, "not-a-number",
                                      "parameter " + name + " must be a number"));
        continue;
      }
      if (info->from_thesis && *value != WorldParams{}.*(info->field)) {
        loaded.overridden_thesis[name] = true;
      }
      loaded.params.*(info->field) = *value;
    }
  }
  if (loaded.params.control_step_ms < 1.0 || loaded.params.physics_substeps < 1.0 ||
      loaded.params.nest_radius_cm >= loaded.params.arena_radius_cm ||
      !(loaded.params.nest_jam_area_fraction > 0.0) ||
      !(loaded.params.nest_push_speed_fraction > 0.0 &&
        loaded.params.nest_push_speed_fraction <= 1.0)) {
    errors.push_back(params_error(file_name, 0, 0, "out-of-range",
                                  "need control_step_ms >= 1, physics_substeps >= 1, "
                                  "nest_radius_cm < arena_radius_cm, nest_jam_area_fraction > 0 "
                                  "and nest_push_speed_fraction in (0, 1]"));
  }
  if (!errors.empty())
    return core::Expected<LoadedParams>(std::move(errors));
  return loaded;
}

core::Expected<LoadedParams> load_params_toml(const std::string& path, const WorldParams& base) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return core::Expected<LoadedParams>::failure(
        params_error(path, 0, 0, "unreadable", "cannot open the parameters file"));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_params_toml(text.str(), path, base);
}

WorldParams lab_profile_params() {
  // The "pseudo-reality": a world that differs from the default one the way real robots would
  // (worn tracks, other light conditions, IR downloads that lose a record now and then). Kept
  // in sync with sim/params/lab.toml by a test.
  WorldParams lab;
  // Version 3 (docs/calibration.md): the nest crowding of the ABC fit against
  // sim/targets/thesis-real.toml (posterior mean, seed 41); prey sensor and nest-light noise of
  // version 2's fit; carry speed lowered from version 2's 1.15 cm/s so that the min_delay
  // scenario (41.0 s) keeps the thesis' 45 ± 5 s, search speed raised to keep ALLIANCE 4x0.01
  // within 10 points of the real robots.
  lab.search_speed_cm_s = 5.2;
  lab.carry_speed_cm_s = 1.05;
  lab.prey_sensor_miss = 0.398;
  lab.prey_sensor_range_cm = 23.1;
  lab.nest_light_noise_deg = 48.6;
  lab.deposit_radius_cm = 18.0;
  lab.nest_jam_area_fraction = 0.685;
  lab.nest_push_speed_fraction = 0.277;
  lab.signal_tune_s = 6.0;  // version 2's (the default world's version 1), not the default's 8.16
  lab.turn_rate_deg_s = 36.0;
  lab.speed_noise = 0.18;
  lab.gripper_close_s = 6.5;
  lab.gripper_open_s = 5.5;
  lab.lost_record_probability = 0.01;
  lab.discard_run_probability = 0.05;
  return lab;
}

std::map<std::string, std::string> parameter_text(
    const WorldParams& params, const std::map<std::string, bool>& overridden_thesis) {
  std::map<std::string, std::string> text;
  for (const ParameterInfo& row : parameter_table()) {
    const bool assumed = !row.from_thesis || overridden_thesis.count(row.name) > 0;
    text[row.name] = format_number(params.*(row.field)) + (assumed ? " assumed" : "");
  }
  return text;
}

}  // namespace preylab::sim
