#pragma once
// The learning strategies: what a robot does with its one learned parameter, the time in the
// nest (docs/method.md §5). One interface for every strategy; adding one is one class and one
// line in strategy_registry() (docs/extending.md).
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "sim/random.hpp"

namespace preylab::sim {

class Strategy {
 public:
  virtual ~Strategy() = default;
  // The learned parameter in its natural unit (P_l per second, or a rest time in seconds).
  [[nodiscard]] virtual double parameter() const = 0;
  // Called at every control step while the robot rests; `rested_ms` counts from the start of
  // the rest (first call: one control step). Returns true when can_go becomes true.
  [[nodiscard]] virtual bool can_go(core::Millis rested_ms, core::Millis control_step_ms,
                                    RandomStream& rng) = 0;
  // A trial ended (back in the nest): success = a prey was deposited, else the robot gave up.
  // `trial_duration_s` runs from leaving the nest to being back in it.
  virtual void on_trial_end(bool success, double trial_duration_s) = 0;
};

struct StrategyInfo {
  core::StrategyId id;
  std::string description;  // one line for `preylab strategies`
  core::ParameterKind parameter_kind;
  std::map<std::string, std::string> constants;  // written into sim log headers
  std::function<std::unique_ptr<Strategy>()> make;
};

// Every built-in strategy, in display order.
[[nodiscard]] const std::vector<StrategyInfo>& strategy_registry();
// nullptr for an unknown id.
[[nodiscard]] const StrategyInfo* find_strategy(const core::StrategyId& id);

// True once per whole second of rest (for strategies that act "once per second").
[[nodiscard]] inline bool whole_second(core::Millis rested_ms, core::Millis control_step_ms) {
  return rested_ms % 1000 < control_step_ms;
}

// ---- the built-in strategies, exposed for step-by-step tests ----------------------------

// Labella's Variable Delta Rule (§5.1).
class LabellaStrategy final : public Strategy {
 public:
  static constexpr double kMin = 0.0015, kMax = 0.05, kInitial = 0.033, kDelta = 0.005;
  [[nodiscard]] double parameter() const override { return leave_probability_; }
  [[nodiscard]] bool can_go(core::Millis rested_ms, core::Millis control_step_ms,
                            RandomStream& rng) override;
  void on_trial_end(bool success, double trial_duration_s) override;

 private:
  double leave_probability_ = kInitial;  // P_l, per second
  int successes_ = 0;
  int failures_ = 0;
};

// ALLIANCE modified for a swarm (§5.2).
class AllianceStrategy final : public Strategy {
 public:
  static constexpr double kTheta = 1.0, kMinDelay = 45.0, kMaxDelay = 228.0;
  static constexpr double kInitialMotivation = 0.87;  // × θ
  [[nodiscard]] double parameter() const override { return task_time_s_; }
  [[nodiscard]] double motivation() const { return motivation_; }
  [[nodiscard]] bool can_go(core::Millis rested_ms, core::Millis control_step_ms,
                            RandomStream& rng) override;
  void on_trial_end(bool success, double trial_duration_s) override;

 private:
  double motivation_ = kInitialMotivation * kTheta;
  double task_time_s_ = kMaxDelay;
  // Running sums of completed trial durations (s) for the mean and sample std dev.
  int trials_ = 0;
  double sum_s_ = 0.0;
  double sum_squares_s2_ = 0.0;
};

// Li et al.'s adaptive line search, modified (§5.3, thesis Algorithm 2).
class LiStrategy final : public Strategy {
 public:
  static constexpr double kWintMin = 1.0, kWintMax = 667.0, kWintInitial = 30.0;
  static constexpr double kE = 1.9, kF = 0.3, kU = 2.0, kV = 0.5;
  enum class Reinforcement { none, success, failure };
  struct State {
    double wint_s = kWintInitial;
    double offset_up = 5.0;                    // Δ+ ∈ [2, 30]
    double offset_down = -5.0;                 // Δ− ∈ [−30, −2]
    double factor_up = 2.4;                    // δ+ ∈ [1.1, 5]
    double factor_down = 0.5;                  // δ− ∈ [0.2, 0.9]
    Reinforcement last = Reinforcement::none;  // r
    int repeat = 0;
  };
  [[nodiscard]] double parameter() const override { return state_.wint_s; }
  [[nodiscard]] const State& state() const { return state_; }
  [[nodiscard]] bool can_go(core::Millis rested_ms, core::Millis control_step_ms,
                            RandomStream& rng) override;
  void on_trial_end(bool success, double trial_duration_s) override;

 private:
  State state_;
};

// Baseline: a constant rest time, no learning.
class FixedStrategy final : public Strategy {
 public:
  static constexpr double kRestS = 60.0;
  [[nodiscard]] double parameter() const override { return kRestS; }
  [[nodiscard]] bool can_go(core::Millis rested_ms, core::Millis control_step_ms,
                            RandomStream& rng) override;
  void on_trial_end(bool /*success*/, double /*trial_duration_s*/) override {}
};

}  // namespace preylab::sim
