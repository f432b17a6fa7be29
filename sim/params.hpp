#pragma once
// The simulated world's parameters: arena, MindS-bot body, sensors, controller and the lab
// profile used to emulate real-robot downloads. Every field documents its unit; `assumed`
// values are not given by the thesis and were calibrated (docs/calibration.md). The full list
// with sources is in docs/simulator.md; versioned defaults live in sim/params/*.toml.
#include <map>
#include <string>
#include <vector>

#include "core/diagnostic.hpp"

namespace preylab::sim {

struct WorldParams {
  // ---- arena (thesis §4.2.2 unless assumed)
  double arena_radius_cm = 120.0;        // thesis: 240 cm diameter
  double nest_radius_cm = 30.0;          // assumed: light-marked central region
  double deposit_radius_cm = 17.5;       // assumed: a carried prey is dropped once the robot's
                                         // centre is this close to the light
  double prey_wall_clearance_cm = 12.0;  // assumed: prey never closer to the wall
  double prey_nest_clearance_cm = 4.0;   // assumed: prey at least this far outside the nest
  double prey_radius_cm = 4.0;           // assumed: plastic cylinder
  // ---- nest crowding (docs/simulator.md, "Nest crowding"): robots parked in the nest are not
  // solid bodies, but a robot moving inside the nest is slowed by the share of the nest's area
  // they cover, phi = Σ parked (robot_radius / nest_radius)²:
  //   speed factor = max(nest_push_speed_fraction, 1 − phi / nest_jam_area_fraction).
  double nest_jam_area_fraction = 0.62;     // assumed, 1: parked-robot area share of the nest
                                            // at which moving freely through it stops
  double nest_push_speed_fraction = 0.255;  // assumed, 1: share of the free speed kept by
                                            // pushing through a jammed nest (never 0)
  // ---- robot body and motion
  double robot_radius_cm = 9.0;           // assumed: bounding circle of a MindS-bot
  double search_speed_cm_s = 4.47;        // assumed
  double carry_speed_cm_s = 0.93;         // assumed: speed with a prey in the gripper
  double turn_rate_deg_s = 40.0;          // assumed: turning on the spot
  double speed_noise = 0.10;              // assumed: relative std dev of track speed per trial
  double explore_turn_rate_per_s = 0.10;  // assumed: random heading changes while exploring
  double explore_turn_max_deg = 120.0;    // assumed: largest random heading change
  double avoid_reverse_s = 1.5;           // assumed: backing off after a bumper hit
  double avoid_turn_min_deg = 60.0;       // assumed: turn after backing off, at least
  double avoid_turn_max_deg = 180.0;      // assumed: and at most
  // ---- sensors and gripper
  double prey_sensor_range_cm = 20.2;        // assumed: front light sensor sees a prey this far
  double prey_sensor_half_angle_deg = 25.0;  // assumed: half-width of its cone
  double prey_sensor_miss = 0.424;           // assumed: probability a reading misses a visible prey
  double gripper_half_width_cm = 4.0;  // assumed: lateral offset a prey may have to be gripped
  double gripper_close_s = 6.0;        // assumed: arms closing (thesis: modelled as a delay)
  double gripper_open_s = 5.0;         // assumed: arms opening at the deposit
  double nest_light_noise_deg = 45.4;  // assumed: std dev of the back light sensor's bearing
  double signal_tune_s = 8.16;  // assumed: the robot stops while it plays its leave/success/give-up
                                // tune (thesis §4.2.3: three music pieces signal these events)
  // ---- controller (thesis §5.1)
  double control_step_ms = 100.0;   // thesis: controllers run every 100 ms
  double search_timeout_s = 228.0;  // thesis: Labella's search time limit
  double physics_substeps = 1.0;    // assumed: motion per step (<1 cm) is far below the body size
  // ---- lab profile only (emulated RCX downloads)
  double lost_record_probability = 0.0;  // assumed: a record lost in the IR download
  double discard_run_probability = 0.0;  // assumed: a run halted by a hardware failure
};

// One row of the parameter table: name, unit, where the default comes from.
struct ParameterInfo {
  const char* name;  // TOML key and log-header key
  const char* unit;
  const char* section;  // TOML table: world, robot, sensors, controller, lab
  bool from_thesis;     // false = assumed
  double WorldParams::*field;
  const char* description;
};
[[nodiscard]] const std::vector<ParameterInfo>& parameter_table();

// Applies a TOML parameters file (schema in sim/params/default.toml) over `base`. Unknown keys
// and non-numeric values are errors. A thesis value changed by the file becomes `assumed`.
struct LoadedParams {
  WorldParams params;
  std::string profile;  // the file's `profile` string, e.g. "default", "lab"
  std::string version;  // the file's `version` string
  std::map<std::string, bool> overridden_thesis;  // thesis keys changed by the file
};
[[nodiscard]] core::Expected<LoadedParams> load_params_toml(const std::string& path,
                                                            const WorldParams& base = {});
[[nodiscard]] core::Expected<LoadedParams> parse_params_toml(const std::string& text,
                                                             const std::string& file_name,
                                                             const WorldParams& base = {});

// The built-in lab profile (same values as sim/params/lab.toml).
[[nodiscard]] WorldParams lab_profile_params();

// Every parameter as log-header text: "12.5" or "12.5 assumed".
[[nodiscard]] std::map<std::string, std::string> parameter_text(
    const WorldParams& params, const std::map<std::string, bool>& overridden_thesis = {});

// Shortest round-trip text of a double, locale-independent.
[[nodiscard]] std::string format_number(double value);

}  // namespace preylab::sim
