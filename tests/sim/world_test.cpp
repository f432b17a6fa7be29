// World and controller: the min_delay scenario, event-sequence invariants of whole runs, and
// the instance generator.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <set>

#include "sim/instances.hpp"
#include "sim/world.hpp"

namespace preylab::sim {
namespace {

TEST(World, PreyJustOutsideTheNestIsRetrievedInAboutMinDelay) {
  // Thesis §5.2: min_delay = 45 s, measured by placing a prey just outside the nest's perimeter
  // in front of a robot (leave, grip, bring it back). Mean over 20 seeds (sensor noise); the
  // shipped default world and the emulated lab profile both keep it within 45 ± 5 s.
  EXPECT_NEAR(min_delay_scenario_s(WorldParams{}, 20).value(), 45.0, 5.0);
  EXPECT_NEAR(min_delay_scenario_s(lab_profile_params(), 20).value(), 45.0, 5.0);
  // The scenario measures the retrieval: a slower carry makes it longer, by about the extra
  // time over the ~12 cm from the nest border to the deposit radius and the prey's approach.
  WorldParams slow;
  slow.carry_speed_cm_s = WorldParams{}.carry_speed_cm_s / 2.0;
  EXPECT_GT(min_delay_scenario_s(slow, 20).value(),
            min_delay_scenario_s(WorldParams{}, 20).value() + 8.0);
}

TEST(World, AWorldThatNeverBringsThePreyHomeIsAnInputError) {
  // A parameters file can make the carry too slow to deposit within the scenario's 300 s: the
  // user's input, refused as a value (the caller names the file).
  WorldParams crawling;
  crawling.carry_speed_cm_s = 0.01;
  const core::Expected<double> min_delay_s = min_delay_scenario_s(crawling, 1);
  ASSERT_FALSE(min_delay_s.ok());
  EXPECT_EQ(min_delay_s.errors().front().code, "no-prey-deposited");
}

// Robot 1 leaves at once; every other robot stays parked in the nest for the whole run.
class FirstRobotOnly final : public Strategy {
 public:
  explicit FirstRobotOnly(bool goes) : goes_(goes) {}
  [[nodiscard]] double parameter() const override { return 0.0; }
  [[nodiscard]] bool can_go(core::Millis, core::Millis, RandomStream&) override { return goes_; }
  void on_trial_end(bool, double) override { goes_ = false; }

 private:
  bool goes_;
};

// Time from robot 1's left_nest to its prey_deposited with `colony` robots, the others parked.
double retrieval_with_parked_robots_s(const WorldParams& world, int colony, std::uint64_t seed) {
  auto made = std::make_shared<int>(0);
  const StrategyInfo first{"first", "", core::ParameterKind::rest_time_s, {}, [made] {
                             return std::make_unique<FirstRobotOnly>((*made)++ == 0);
                           }};
  core::Instance instance;
  instance.id = "crowding";
  instance.duration_ms = 300'000;
  instance.prey.push_back(core::Prey{
      0, world.nest_radius_cm + world.prey_nest_clearance_cm + world.prey_radius_cm, 0.0});
  const RunSpec spec{core::Setup{colony, 0.01}, &first, &instance, seed, 0, 300'000, false};
  core::Millis left = -1, deposited = -1;
  for (const core::Event& e : simulate_run(spec, world).events) {
    if (e.robot == 1 && e.kind == core::EventKind::left_nest && left < 0)
      left = e.t_ms;
    if (e.robot == 1 && e.kind == core::EventKind::prey_deposited)
      deposited = e.t_ms;
  }
  EXPECT_GT(deposited, left);
  return static_cast<double>(deposited - left) / 1000.0;
}

TEST(World, ParkedRobotsSlowMotionInsideTheNest) {
  // docs/simulator.md, "Nest crowding": 5 parked robots of radius 9 cm cover
  // phi = 5 × 81 / 900 = 0.45 of the 30-cm nest. With a jam share of 0.3 a robot inside the nest
  // moves at the pushing speed only (20 % of its free speed), so bringing the prey from the nest
  // border to the deposit radius (12 cm at the carry speed) and leaving (~12 cm at the search
  // speed) take 5× as long; outside the nest nothing changes.
  WorldParams jammed;
  jammed.nest_jam_area_fraction = 0.3;
  jammed.nest_push_speed_fraction = 0.2;
  WorldParams free_nest = jammed;
  free_nest.nest_jam_area_fraction = 1e12;  // crowding practically off
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const double alone = retrieval_with_parked_robots_s(jammed, 1, seed);
    const double crowded = retrieval_with_parked_robots_s(jammed, 6, seed);
    const double in_nest_s = 12.0 / jammed.carry_speed_cm_s + 12.0 / jammed.search_speed_cm_s;
    EXPECT_GT(crowded - alone, 0.6 * 4.0 * in_nest_s) << "seed " << seed;
    EXPECT_LT(crowded - alone, 1.6 * 4.0 * in_nest_s) << "seed " << seed;
    // Without crowding the parked robots change nothing: they are not solid bodies.
    EXPECT_NEAR(retrieval_with_parked_robots_s(free_nest, 6, seed),
                retrieval_with_parked_robots_s(free_nest, 1, seed), 0.5)
        << "seed " << seed;
  }
  // The effect grows with the colony: 2 robots (phi = 0.09) slow it less than 6.
  const double two = retrieval_with_parked_robots_s(jammed, 2, 3);
  EXPECT_GT(two, retrieval_with_parked_robots_s(jammed, 1, 3));
  EXPECT_LT(two, retrieval_with_parked_robots_s(jammed, 6, 3));
}

core::Run simulate(const std::string& strategy, int size, double p, int run_index,
                   core::Instance* instance_out = nullptr) {
  const WorldParams world;
  static std::map<std::pair<double, int>, core::Instance> cache;
  auto& instance = cache[{p, run_index}];
  if (instance.id.empty())
    instance = generate_instance(p, run_index, 11, 3'600'000, world);
  if (instance_out != nullptr)
    *instance_out = instance;
  const core::Setup setup{size, p};
  const RunSpec spec{setup,     find_strategy(strategy),
                     &instance, run_seed(11, setup, run_index),
                     run_index, 3'600'000,
                     false};
  return simulate_run(spec, world);
}

TEST(World, EventsFollowTheControllerStateMachine) {
  for (const char* strategy : {"labella", "alliance", "li", "fixed"}) {
    core::Instance instance;
    const core::Run run = simulate(strategy, 4, 0.01, 3, &instance);
    ASSERT_EQ(run.robots.size(), 4u);
    EXPECT_EQ(run.strategy, strategy);
    EXPECT_EQ(run.parameters.at("search_timeout_s"), "228");  // thesis value, not assumed
    EXPECT_EQ(run.parameters.at("nest_radius_cm"), "30 assumed");
    // Every robot starts with its parameter at t = 0.
    for (int robot = 1; robot <= 4; ++robot) {
      const core::Event& e = run.events[static_cast<std::size_t>(robot - 1)];
      EXPECT_EQ(e.t_ms, 0);
      EXPECT_EQ(e.robot, robot);
      EXPECT_EQ(e.kind, core::EventKind::parameter);
    }
    // Per robot: left → (gripped → deposited | gave_up) → back → parameter.
    enum class Phase { resting, out, carrying, failed, back };
    std::map<int, Phase> phase;
    std::map<int, core::Millis> left_at;
    std::set<int> deposited_prey;
    core::Millis previous_t = 0;
    int trials = 0, successes = 0, failures = 0;
    for (const core::Event& e : run.events) {
      ASSERT_GE(e.t_ms, previous_t);
      previous_t = e.t_ms;
      ASSERT_GE(e.robot, 1);
      ASSERT_LE(e.robot, 4);
      Phase& ph = phase[e.robot];
      switch (e.kind) {
        case core::EventKind::left_nest:
          ASSERT_EQ(ph, Phase::resting);
          ph = Phase::out;
          left_at[e.robot] = e.t_ms;
          ++trials;
          break;
        case core::EventKind::prey_gripped: {
          ASSERT_EQ(ph, Phase::out);
          ph = Phase::carrying;
          const auto index = static_cast<std::size_t>(e.value);
          ASSERT_LT(index, instance.prey.size());
          EXPECT_LT(instance.prey[index].appear_ms, e.t_ms);  // only a prey already there
          break;
        }
        case core::EventKind::prey_deposited:
          ASSERT_EQ(ph, Phase::carrying);
          EXPECT_TRUE(deposited_prey.insert(static_cast<int>(e.value)).second) << "twice";
          ph = Phase::back;
          ++successes;
          break;
        case core::EventKind::gave_up:
          ASSERT_EQ(ph, Phase::out);
          // The search timeout (228 s, thesis §5.1) runs from leaving the nest.
          EXPECT_GE(e.t_ms - left_at[e.robot], 228'000);
          ph = Phase::failed;
          ++failures;
          break;
        case core::EventKind::back_in_nest:
          ASSERT_TRUE(ph == Phase::back || ph == Phase::failed);
          ph = Phase::back;
          break;
        case core::EventKind::parameter:
          if (e.t_ms > 0) {
            ASSERT_EQ(ph, Phase::back);
            ph = Phase::resting;
          }
          break;
      }
    }
    EXPECT_GT(trials, 10) << strategy;
    EXPECT_GT(successes, 5) << strategy;
    EXPECT_GT(failures, 0) << strategy;
  }
}

TEST(World, SameSpecSameRun) {
  const core::Run a = simulate("labella", 6, 0.02, 1);
  const core::Run b = simulate("labella", 6, 0.02, 1);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].t_ms, b.events[i].t_ms);
    EXPECT_EQ(a.events[i].kind, b.events[i].kind);
  }
  const core::Run other_seed = simulate("labella", 6, 0.02, 2);
  EXPECT_NE(a.events.size(), other_seed.events.size());
}

TEST(Instances, DeterministicUniformOutsideTheNest) {
  const WorldParams world;
  const core::Instance a = generate_instance(0.01, 7, 42, 3'600'000, world);
  const core::Instance b = generate_instance(0.01, 7, 42, 3'600'000, world);
  EXPECT_EQ(a.id, "p0.01-s0007");
  ASSERT_EQ(a.prey.size(), b.prey.size());
  for (std::size_t i = 0; i < a.prey.size(); ++i) {
    EXPECT_EQ(a.prey[i].appear_ms, b.prey[i].appear_ms);
    EXPECT_EQ(a.prey[i].x_cm, b.prey[i].x_cm);
  }
  const core::Instance other = generate_instance(0.01, 8, 42, 3'600'000, world);
  EXPECT_NE(other.seed, a.seed);
  // Over 200 instances at p = 0.01 the mean count is 36 per hour (methodology §2: ≈36 prey/h);
  // sd of the mean ≈ 6/sqrt(200) = 0.42.
  double total = 0.0;
  double inner_count = 0.0;
  const double inner = world.nest_radius_cm + world.prey_nest_clearance_cm + world.prey_radius_cm;
  const double outer = world.arena_radius_cm - world.prey_wall_clearance_cm - world.prey_radius_cm;
  const double middle = std::sqrt((inner * inner + outer * outer) / 2.0);  // splits the area
  for (int k = 0; k < 200; ++k) {
    const core::Instance instance = generate_instance(0.01, k, 5, 3'600'000, world);
    total += static_cast<double>(instance.prey.size());
    core::Millis previous = -1;
    for (const core::Prey& prey : instance.prey) {
      const double r = std::hypot(prey.x_cm, prey.y_cm);
      EXPECT_GE(r, inner - 0.1);
      EXPECT_LE(r, outer + 0.1);
      EXPECT_EQ(prey.appear_ms % 1000, 0);  // one trial per second
      EXPECT_GT(prey.appear_ms, previous);
      previous = prey.appear_ms;
      inner_count += r < middle ? 1.0 : 0.0;
    }
  }
  EXPECT_NEAR(total / 200.0, 36.0, 2.0);
  // Uniform over the area: half the prey inside the radius that halves the annulus.
  EXPECT_NEAR(inner_count / total, 0.5, 0.03);
}

}  // namespace
}  // namespace preylab::sim
