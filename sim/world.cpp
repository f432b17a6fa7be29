#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "sim/random.hpp"

namespace preylab::sim {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
// Turning on the spot happens when the wanted heading is further off than this; smaller
// corrections are made while driving.
constexpr double kTurnInPlaceRad = 30.0 * kDegToRad;

double wrap_angle(double angle) {
  while (angle > kPi)
    angle -= 2.0 * kPi;
  while (angle < -kPi)
    angle += 2.0 * kPi;
  return angle;
}

// Controller states (docs/method.md §4) plus the timed actions inside them.
enum class Mode {
  rest,        // in the nest until can_go
  signal_out,  // playing the leave tune, then Search
  search,      // exploring / approaching a seen prey
  gripping,    // arms closing around a prey
  retrieve,    // carrying the prey home, back to the light
  depositing,  // arms opening in the nest, then the success tune
  give_up,     // playing the give-up tune, then homing
  homing,      // returning empty after a failure
};

struct PreySlot {
  double x_cm = 0.0;
  double y_cm = 0.0;
  int index = 0;  // in the instance
};

struct RobotState {
  int id = 0;
  double x_cm = 0.0, y_cm = 0.0;
  double heading_rad = 0.0;  // where the front (gripper) points
  Mode mode = Mode::rest;
  core::Millis mode_ms = 0;  // time spent in the current timed action
  core::Millis rested_ms = 0;
  core::Millis trial_start_ms = 0;
  core::Millis search_ms = 0;
  double avoid_left_s = 0.0;      // > 0: backing off (or pulling forward) after a bump
  double avoid_direction = -1.0;  // -1 reverse, +1 forward
  bool avoid_turn_pending = false;
  double avoid_turn_rad = 0.0;
  double wander_target_rad = 0.0;
  double speed_factor = 1.0;  // per-trial track speed multiplier
  int carried_prey = -1;      // instance index, or -1
  std::unique_ptr<Strategy> strategy;
  RandomStream rng{0};
};

class World {
 public:
  World(const RunSpec& spec, const WorldParams& params)
      : spec_(spec),
        p_(params),
        dt_ms_(static_cast<core::Millis>(params.control_step_ms)),
        dt_s_(params.control_step_ms / 1000.0) {
    const int n = spec.setup.colony_size;
    robots_.resize(static_cast<std::size_t>(n));
    const double start_radius = std::max(0.0, p_.nest_radius_cm - p_.robot_radius_cm);
    for (int i = 0; i < n; ++i) {
      RobotState& r = robots_[static_cast<std::size_t>(i)];
      r.id = i + 1;
      const double angle = 2.0 * kPi * i / n;
      r.x_cm = start_radius * std::cos(angle);
      r.y_cm = start_radius * std::sin(angle);
      r.heading_rad = angle;  // back to the light
      r.strategy = spec.strategy->make();
      r.rng = RandomStream(
          stream_key(spec.run_seed, StreamDomain::robot, static_cast<std::uint64_t>(r.id)));
    }
    present_.reserve(spec.instance->prey.size());
  }

  core::Run run(RunStatistics* statistics) {
    core::Run out;
    out.source = core::RunSource::sim;
    out.emulated = spec_.emulated;
    out.setup = spec_.setup;
    out.strategy = spec_.strategy->id;
    out.parameter_kind = spec_.strategy->parameter_kind;
    out.instance_id = spec_.instance->id;
    out.instance_hash = spec_.instance->content_hash;
    out.seed = spec_.run_seed;
    out.run_index = spec_.run_index;
    out.duration_ms = spec_.duration_ms;
    for (const RobotState& r : robots_)
      out.robots.push_back(core::Robot{r.id, ""});
    events_ = &out.events;
    events_->reserve(static_cast<std::size_t>(64 * robots_.size()) +
                     4 * spec_.instance->prey.size());
    for (RobotState& r : robots_)
      log(0, r, core::EventKind::parameter, r.strategy->parameter());

    std::size_t next_prey = 0;
    const auto& prey = spec_.instance->prey;
    std::uint64_t robot_steps = 0;
    for (core::Millis t = dt_ms_; t <= spec_.duration_ms; t += dt_ms_) {
      // Prey that appeared during (t - dt, t] are placed now.
      while (next_prey < prey.size() && prey[next_prey].appear_ms < t) {
        present_.push_back(
            PreySlot{prey[next_prey].x_cm, prey[next_prey].y_cm, static_cast<int>(next_prey)});
        ++next_prey;
      }
      for (RobotState& r : robots_) {
        step(t, r);
        if (r.mode != Mode::rest)
          ++robot_steps;
      }
    }
    if (statistics != nullptr) {
      statistics->robot_steps = robot_steps;
      statistics->appeared_prey = static_cast<int>(next_prey);
      statistics->captured_prey = captured_;
    }
    out.parameters = parameter_text(p_);
    for (const auto& [key, value] : spec_.strategy->constants)
      out.parameters[key] = value;
    out.id = core::run_key(out);
    return out;
  }

 private:
  void log(core::Millis t, const RobotState& r, core::EventKind kind, double value) {
    events_->push_back(core::Event{t, r.id, kind, value});
  }
  static double nan() { return std::numeric_limits<double>::quiet_NaN(); }

  [[nodiscard]] double distance_to_centre(const RobotState& r) const {
    return std::hypot(r.x_cm, r.y_cm);
  }

  void end_trial(core::Millis t, RobotState& r, bool success) {
    log(t, r, core::EventKind::back_in_nest, nan());
    const double duration_s = static_cast<double>(t - r.trial_start_ms) / 1000.0;
    r.strategy->on_trial_end(success, duration_s);
    log(t, r, core::EventKind::parameter, r.strategy->parameter());
    r.mode = Mode::rest;
    r.rested_ms = 0;
  }

  void step(core::Millis t, RobotState& r) {
    switch (r.mode) {
      case Mode::rest:
        r.rested_ms += dt_ms_;
        if (r.strategy->can_go(r.rested_ms, dt_ms_, r.rng)) {
          log(t, r, core::EventKind::left_nest, nan());
          r.trial_start_ms = t;
          r.search_ms = 0;
          r.mode = Mode::signal_out;
          r.mode_ms = 0;
          r.speed_factor = std::max(0.3, 1.0 + p_.speed_noise * r.rng.normal());
          r.avoid_left_s = 0.0;
          r.avoid_turn_pending = false;
          // nest_exiting: face away from the light.
          r.wander_target_rad = std::atan2(r.y_cm, r.x_cm);
        }
        return;
      case Mode::signal_out:
        r.search_ms += dt_ms_;
        if (timed(r, p_.signal_tune_s))
          r.mode = Mode::search;
        return;
      case Mode::search:
        r.search_ms += dt_ms_;
        search(t, r);
        return;
      case Mode::gripping:
        if (timed(r, p_.gripper_close_s)) {
          log(t, r, core::EventKind::prey_gripped, r.carried_prey);
          enter_without_avoidance(r, Mode::retrieve);
        }
        return;
      case Mode::retrieve:
        if (distance_to_centre(r) <= p_.deposit_radius_cm) {
          r.mode = Mode::depositing;
          r.mode_ms = 0;
          return;
        }
        go_home(r, p_.carry_speed_cm_s);
        return;
      case Mode::depositing:
        if (timed(r, p_.gripper_open_s + p_.signal_tune_s)) {
          log(t, r, core::EventKind::prey_deposited, r.carried_prey);
          r.carried_prey = -1;
          ++captured_;
          end_trial(t, r, true);
        }
        return;
      case Mode::give_up:
        if (timed(r, p_.signal_tune_s))
          enter_without_avoidance(r, Mode::homing);
        return;
      case Mode::homing:
        if (distance_to_centre(r) <= p_.nest_radius_cm) {
          end_trial(t, r, false);
          return;
        }
        go_home(r, p_.search_speed_cm_s);
        return;
    }
  }

  // Enters `mode` with no obstacle avoidance under way: the new mode steers afresh.
  static void enter_without_avoidance(RobotState& r, Mode mode) {
    r.mode = mode;
    r.avoid_left_s = 0.0;
    r.avoid_turn_pending = false;
  }

  // Counts a timed action; true when it is complete.
  bool timed(RobotState& r, double duration_s) {
    r.mode_ms += dt_ms_;
    if (static_cast<double>(r.mode_ms) >= duration_s * 1000.0) {
      r.mode_ms = 0;
      return true;
    }
    return false;
  }

  // Search: gripping > avoiding > exploring (thesis Table 5.1).
  void search(core::Millis t, RobotState& r) {
    if (r.avoid_left_s > 0.0 || r.avoid_turn_pending) {
      avoid(r, p_.search_speed_cm_s);
      return;
    }
    // Front light sensor: the nearest prey within range and cone, missed with some probability.
    const PreySlot* seen = nullptr;
    double seen_distance = std::numeric_limits<double>::infinity();
    const double half_cone = p_.prey_sensor_half_angle_deg * kDegToRad;
    const double range = p_.prey_sensor_range_cm + p_.robot_radius_cm + p_.prey_radius_cm;
    for (std::size_t i = 0; i < present_.size(); ++i) {
      const double dx = present_[i].x_cm - r.x_cm;
      const double dy = present_[i].y_cm - r.y_cm;
      const double d2 = dx * dx + dy * dy;
      if (d2 > range * range || d2 >= seen_distance * seen_distance)
        continue;
      const double bearing = wrap_angle(std::atan2(dy, dx) - r.heading_rad);
      if (std::abs(bearing) > half_cone)
        continue;
      seen = &present_[i];
      seen_distance = std::sqrt(d2);
    }
    if (seen != nullptr && r.rng.bernoulli(p_.prey_sensor_miss))
      seen = nullptr;

    if (seen == nullptr && static_cast<double>(r.search_ms) >= p_.search_timeout_s * 1000.0) {
      log(t, r, core::EventKind::gave_up, nan());
      r.mode = Mode::give_up;
      r.mode_ms = 0;
      return;
    }
    const double distance = distance_to_centre(r);
    if (seen != nullptr) {
      r.wander_target_rad = std::atan2(seen->y_cm - r.y_cm, seen->x_cm - r.x_cm);
    } else if (distance < p_.nest_radius_cm) {
      r.wander_target_rad = std::atan2(r.y_cm, r.x_cm);  // nest_exiting: away from the light
    } else if (r.rng.bernoulli(p_.explore_turn_rate_per_s * dt_s_)) {
      const double max_turn = p_.explore_turn_max_deg * kDegToRad;
      r.wander_target_rad = wrap_angle(r.heading_rad + r.rng.uniform(-max_turn, max_turn));
    }
    const bool moved = drive_towards(r, r.wander_target_rad, +1.0, p_.search_speed_cm_s);
    if (!moved)
      return;
    // Contacts after the move: a prey between the arms is gripped; anything else at the front
    // presses the front bumper.
    const double contact = p_.robot_radius_cm + p_.prey_radius_cm;
    for (std::size_t i = 0; i < present_.size(); ++i) {
      const double dx = present_[i].x_cm - r.x_cm;
      const double dy = present_[i].y_cm - r.y_cm;
      if (dx * dx + dy * dy > contact * contact)
        continue;
      const double forward = dx * std::cos(r.heading_rad) + dy * std::sin(r.heading_rad);
      const double lateral = -dx * std::sin(r.heading_rad) + dy * std::cos(r.heading_rad);
      if (forward <= 0.0)
        continue;  // behind the body: not sensed
      if (std::abs(lateral) <= p_.gripper_half_width_cm) {
        r.carried_prey = present_[i].index;
        present_[i] = present_.back();
        present_.pop_back();
        r.mode = Mode::gripping;
        r.mode_ms = 0;
        return;
      }
      start_avoid(r, -1.0);
      return;
    }
  }

  // back_light_following: reverse towards the light (the back sensor faces it), avoiding
  // obstacles hit by the back bumper.
  void go_home(RobotState& r, double speed_cm_s) {
    if (r.avoid_left_s > 0.0 || r.avoid_turn_pending) {
      avoid(r, speed_cm_s);
      return;
    }
    const double away_from_light = std::atan2(r.y_cm, r.x_cm);
    const double noisy = away_from_light + p_.nest_light_noise_deg * kDegToRad * r.rng.normal();
    drive_towards(r, noisy, -1.0, speed_cm_s);
  }

  void start_avoid(RobotState& r, double direction) {
    r.avoid_left_s = p_.avoid_reverse_s;
    r.avoid_direction = direction;
    const double turn = r.rng.uniform(p_.avoid_turn_min_deg, p_.avoid_turn_max_deg) * kDegToRad;
    r.avoid_turn_rad = wrap_angle(r.heading_rad + (r.rng.bernoulli(0.5) ? turn : -turn));
    r.avoid_turn_pending = true;
  }

  // avoiding: back off (or pull forward after a back-bumper hit), then turn on the spot.
  void avoid(RobotState& r, double speed_cm_s) {
    if (r.avoid_left_s > 0.0) {
      r.avoid_left_s -= dt_s_;
      translate(r, r.avoid_direction * speed_cm_s, false);
      return;
    }
    if (turn_towards(r, r.avoid_turn_rad)) {
      r.avoid_turn_pending = false;
      r.wander_target_rad = r.heading_rad;
    }
  }

  // Turns on the spot; true when the heading is reached.
  bool turn_towards(RobotState& r, double target_rad) {
    const double max_step = p_.turn_rate_deg_s * kDegToRad * dt_s_ * r.speed_factor;
    const double diff = wrap_angle(target_rad - r.heading_rad);
    if (std::abs(diff) <= max_step) {
      r.heading_rad = wrap_angle(target_rad);
      return true;
    }
    r.heading_rad = wrap_angle(r.heading_rad + (diff > 0 ? max_step : -max_step));
    return false;
  }

  // Heads for target_rad (turning on the spot when far off) and drives forward (+1) or
  // backward (−1). False when the step was spent turning or ended on a bumper.
  bool drive_towards(RobotState& r, double target_rad, double direction, double speed_cm_s) {
    const double diff = wrap_angle(target_rad - r.heading_rad);
    if (std::abs(diff) > kTurnInPlaceRad) {
      turn_towards(r, target_rad);
      return false;
    }
    turn_towards(r, target_rad);
    return translate(r, direction * speed_cm_s, true);
  }

  // Nest crowding (docs/simulator.md): a robot whose centre is inside the nest moves at this
  // share of its free speed. Parked robots are not solid bodies (five parked at the deposit
  // radius would seal it); their mean effect is a slowdown by the share of the nest's area
  // they cover, phi, reaching the pushing speed at phi = nest_jam_area_fraction (Greenshields'
  // linear speed-density law). No random draw: the default world stays deterministic.
  [[nodiscard]] double nest_crowding_factor(const RobotState& r) const {
    const double nest2 = p_.nest_radius_cm * p_.nest_radius_cm;
    if (r.x_cm * r.x_cm + r.y_cm * r.y_cm >= nest2)
      return 1.0;
    int parked = 0;
    for (const RobotState& other : robots_) {
      if (&other != &r && other.mode == Mode::rest &&
          other.x_cm * other.x_cm + other.y_cm * other.y_cm < nest2)
        ++parked;
    }
    if (parked == 0)
      return 1.0;
    const double covered = parked * p_.robot_radius_cm * p_.robot_radius_cm / nest2;  // phi, 1
    return std::max(p_.nest_push_speed_fraction, 1.0 - covered / p_.nest_jam_area_fraction);
  }

  // Moves along the heading at `velocity_cm_s` (negative = backward) in physics substeps.
  // A wall or another active robot in the way stops the move; when `react` is set the bumper
  // on that side starts the avoiding behaviour. False when a bumper was pressed.
  bool translate(RobotState& r, double velocity_cm_s, bool react) {
    const int substeps = std::max(1, static_cast<int>(p_.physics_substeps));
    const double step_cm =
        velocity_cm_s * r.speed_factor * nest_crowding_factor(r) * dt_s_ / substeps;
    const double cx = std::cos(r.heading_rad), cy = std::sin(r.heading_rad);
    const double wall = p_.arena_radius_cm - p_.robot_radius_cm;
    const double body = 2.0 * p_.robot_radius_cm;
    for (int s = 0; s < substeps; ++s) {
      const double nx = r.x_cm + step_cm * cx;
      const double ny = r.y_cm + step_cm * cy;
      bool blocked = nx * nx + ny * ny > wall * wall;
      for (const RobotState& other : robots_) {
        if (blocked)
          break;
        if (&other == &r || other.mode == Mode::rest)
          continue;  // resting robots are parked
        const double ox = other.x_cm - nx, oy = other.y_cm - ny;
        const double new_d2 = ox * ox + oy * oy;
        if (new_d2 >= body * body)
          continue;
        const double old_dx = other.x_cm - r.x_cm, old_dy = other.y_cm - r.y_cm;
        // Only a move that brings the bodies closer is a contact (lets overlaps separate).
        if (new_d2 < old_dx * old_dx + old_dy * old_dy)
          blocked = true;
      }
      if (blocked) {
        if (react)
          start_avoid(r, velocity_cm_s > 0 ? -1.0 : +1.0);
        return false;
      }
      r.x_cm = nx;
      r.y_cm = ny;
    }
    return true;
  }

  const RunSpec& spec_;
  const WorldParams& p_;
  core::Millis dt_ms_;
  double dt_s_;
  std::vector<RobotState> robots_;
  std::vector<PreySlot> present_;
  std::vector<core::Event>* events_ = nullptr;
  int captured_ = 0;
};

}  // namespace

core::Run simulate_run(const RunSpec& spec, const WorldParams& params, RunStatistics* statistics) {
  World world(spec, params);
  return world.run(statistics);
}

namespace {
// Leaves the nest at once (the min_delay scenario).
class LeaveAtOnce final : public Strategy {
 public:
  [[nodiscard]] double parameter() const override { return 0.0; }
  [[nodiscard]] bool can_go(core::Millis, core::Millis, RandomStream&) override { return true; }
  void on_trial_end(bool, double) override {}
};
}  // namespace

core::Expected<double> min_delay_scenario_s(const WorldParams& params, int seeds) {
  const StrategyInfo now{"now", "", core::ParameterKind::rest_time_s, {}, [] {
                           return std::make_unique<LeaveAtOnce>();
                         }};
  constexpr core::Millis kLimitMs = 300'000;
  core::Instance instance;
  instance.id = "min-delay";
  instance.duration_ms = kLimitMs;
  // Robot 1 starts at angle 0 facing +x; the prey sits just outside the nest in front of it.
  instance.prey.push_back(core::Prey{
      0, params.nest_radius_cm + params.prey_nest_clearance_cm + params.prey_radius_cm, 0.0});
  double total_s = 0.0;
  for (int seed = 0; seed < seeds; ++seed) {
    RunSpec spec;
    spec.setup = core::Setup{1, 0.01};
    spec.strategy = &now;
    spec.instance = &instance;
    spec.run_seed = static_cast<std::uint64_t>(seed);
    spec.duration_ms = kLimitMs;
    const core::Run run = simulate_run(spec, params);
    core::Millis left = -1, deposited = -1;
    for (const core::Event& e : run.events) {
      if (e.kind == core::EventKind::left_nest && left < 0)
        left = e.t_ms;
      if (e.kind == core::EventKind::prey_deposited && deposited < 0)
        deposited = e.t_ms;
    }
    if (left < 0 || deposited <= left) {
      return core::input_error({}, "no-prey-deposited",
                               "min_delay scenario: seed " + std::to_string(seed) +
                                   " did not deposit the prey within 300 s");
    }
    total_s += static_cast<double>(deposited - left) / 1000.0;
  }
  return total_s / seeds;
}

std::uint64_t run_seed(std::uint64_t campaign_seed, const core::Setup& setup, int run_index) {
  // Keyed by the setup's text so that sizes and probabilities never collide.
  const std::uint64_t key = core::fnv1a_64(setup.key());
  return stream_key(derive_key(campaign_seed, key), StreamDomain::run,
                    static_cast<std::uint64_t>(run_index));
}

}  // namespace preylab::sim
