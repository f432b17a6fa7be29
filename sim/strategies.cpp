#include <algorithm>
#include <cmath>

#include "core/strategy_kinds.hpp"
#include "sim/params.hpp"
#include "sim/strategy.hpp"

namespace preylab::sim {

// ---- Labella -----------------------------------------------------------------------------
bool LabellaStrategy::can_go(core::Millis rested_ms, core::Millis control_step_ms,
                             RandomStream& rng) {
  // Once per second: draw U(0,1) and leave when U <= P_l.
  if (!whole_second(rested_ms, control_step_ms))
    return false;
  return rng.uniform() <= leave_probability_;
}

void LabellaStrategy::on_trial_end(bool success, double /*trial_duration_s*/) {
  if (success) {
    ++successes_;
    failures_ = 0;
    leave_probability_ = std::min(kMax, leave_probability_ + successes_ * kDelta);
  } else {
    ++failures_;
    successes_ = 0;
    leave_probability_ = std::max(kMin, leave_probability_ - failures_ * kDelta);
  }
}

// ---- ALLIANCE ----------------------------------------------------------------------------
bool AllianceStrategy::can_go(core::Millis rested_ms, core::Millis control_step_ms,
                              RandomStream& /*rng*/) {
  // Once per second: m(t) = [m(t-1) + impatience(t)] · acquiescence(t), acquiescence = 1 while
  // resting; impatience = δ_fast = θ / (min_delay + (task_time − low)·scale) = θ / task_time.
  if (!whole_second(rested_ms, control_step_ms))
    return false;
  motivation_ += kTheta / task_time_s_;
  if (motivation_ > kTheta) {
    return true;
  }
  return false;
}

void AllianceStrategy::on_trial_end(bool /*success*/, double trial_duration_s) {
  ++trials_;
  sum_s_ += trial_duration_s;
  sum_squares_s2_ += trial_duration_s * trial_duration_s;
  const double mean = sum_s_ / trials_;
  double sample_sd = 0.0;
  if (trials_ >= 2) {
    const double variance = (sum_squares_s2_ - trials_ * mean * mean) / (trials_ - 1);
    sample_sd = std::sqrt(std::max(0.0, variance));
  }
  task_time_s_ = std::max(kMinDelay, mean + sample_sd);
  motivation_ = 0.0;  // decision: a new rest starts from zero motivation
}

// ---- Li ----------------------------------------------------------------------------------
bool LiStrategy::can_go(core::Millis rested_ms, core::Millis /*control_step_ms*/,
                        RandomStream& /*rng*/) {
  return static_cast<double>(rested_ms) >= state_.wint_s * 1000.0;
}

namespace {
// One side of Li's line search, with its bounds: the offset and factor a success (down) or a
// failure (up) applies to WINT.
struct LiStep {
  double* offset;
  double* factor;
  double offset_low, offset_high, factor_low, factor_high;
  void clamp() const {
    *offset = std::clamp(*offset, offset_low, offset_high);
    *factor = std::clamp(*factor, factor_low, factor_high);
  }
};
}  // namespace

void LiStrategy::on_trial_end(bool success, double /*trial_duration_s*/) {
  State& s = state_;
  const auto clamp_wint = [&s] { s.wint_s = std::clamp(s.wint_s, kWintMin, kWintMax); };
  const LiStep up{&s.offset_up, &s.factor_up, 2.0, 30.0, 1.1, 5.0};
  const LiStep down{&s.offset_down, &s.factor_down, -30.0, -2.0, 0.2, 0.9};
  // A success steps down and a failure up; the outcome's own step and the opposite one are
  // treated alike, so one rule serves both.
  const LiStep& step = success ? down : up;
  const LiStep& opposite = success ? up : down;
  const Reinforcement outcome = success ? Reinforcement::success : Reinforcement::failure;
  if (s.last == Reinforcement::none) {
    s.repeat = 0;
  } else if (s.last == outcome) {
    if (s.repeat == 1) {
      *step.offset = kE * *step.offset;
      *step.factor = *step.factor + kF * (*step.factor - 1.0);
      step.clamp();
    }
    s.repeat = 1 - s.repeat;
  } else {  // undo the last step of the opposite outcome
    s.wint_s = s.wint_s / *opposite.factor - *opposite.offset;
    clamp_wint();
    *opposite.offset = *opposite.offset / kU;
    *opposite.factor = *opposite.factor - kV * (*opposite.factor - 1.0);
    opposite.clamp();
    s.repeat = 0;
  }
  s.wint_s = *step.factor * (s.wint_s + *step.offset);
  clamp_wint();
  s.last = outcome;
}

// ---- fixed -------------------------------------------------------------------------------
bool FixedStrategy::can_go(core::Millis rested_ms, core::Millis /*control_step_ms*/,
                           RandomStream& /*rng*/) {
  return static_cast<double>(rested_ms) >= kRestS * 1000.0;
}

// ---- registry ----------------------------------------------------------------------------
// Explicit registration (no static self-registration: the linker drops unused objects of a
// static library). Adding a strategy = one entry here.
const std::vector<StrategyInfo>& strategy_registry() {
  // Parameter kinds from core's one table (parsers read the same one).
  const auto kind = [](std::string_view id) { return *core::builtin_parameter_kind(id); };
  const auto n = [](double v) { return format_number(v); };
  static const std::vector<StrategyInfo> registry = {
      {"labella",
       "Labella's Variable Delta Rule: leave with probability P_l per second; success raises, "
       "failure lowers P_l by consecutive-count x delta",
       kind("labella"),
       {{"labella.p_min", n(LabellaStrategy::kMin)},
        {"labella.p_max", n(LabellaStrategy::kMax)},
        {"labella.p_initial", n(LabellaStrategy::kInitial)},
        {"labella.delta", n(LabellaStrategy::kDelta) + " decision"}},
       [] { return std::make_unique<LabellaStrategy>(); }},
      {"alliance",
       "ALLIANCE modified for a swarm: motivation grows by theta/task_time per second; "
       "task_time = mean + sd of past trial durations",
       kind("alliance"),
       {{"alliance.theta", n(AllianceStrategy::kTheta) + " decision"},
        {"alliance.min_delay_s", n(AllianceStrategy::kMinDelay)},
        {"alliance.max_delay_s", n(AllianceStrategy::kMaxDelay)},
        {"alliance.initial_motivation", n(AllianceStrategy::kInitialMotivation)}},
       [] { return std::make_unique<AllianceStrategy>(); }},
      {"li",
       "Li et al.'s adaptive line search, modified: waiting-in-nest time WINT shrinks on "
       "success, grows on failure, with adaptive offsets and factors",
       kind("li"),
       {{"li.wint_min_s", n(LiStrategy::kWintMin)},
        {"li.wint_max_s", n(LiStrategy::kWintMax)},
        {"li.wint_initial_s", n(LiStrategy::kWintInitial)},
        {"li.E", n(LiStrategy::kE)},
        {"li.F", n(LiStrategy::kF)},
        {"li.U", n(LiStrategy::kU)},
        {"li.V", n(LiStrategy::kV)}},
       [] { return std::make_unique<LiStrategy>(); }},
      {"fixed",
       "Baseline without learning: every robot rests a constant 60 s in the nest",
       kind("fixed"),
       {{"fixed.rest_s", n(FixedStrategy::kRestS)}},
       [] { return std::make_unique<FixedStrategy>(); }},
  };
  return registry;
}

const StrategyInfo* find_strategy(const core::StrategyId& id) {
  for (const StrategyInfo& info : strategy_registry()) {
    if (info.id == id)
      return &info;
  }
  return nullptr;
}

}  // namespace preylab::sim
