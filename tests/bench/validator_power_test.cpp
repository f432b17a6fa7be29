// The short fixed-seed version of bench/validation (issue 9, item 4): pseudo-realities of the
// default world validated as `preylab validate` does. A lab world equal to the sim (independent
// noise) must not be called contradicted; a lab that mixed up which brick ran which program
// (strategy labels rotated) must be. The full rates over replicates are in docs/benchmarks.md.
#include <gtest/gtest.h>

#include <string>

#include "bench/validation/pseudo_reality.hpp"
#include "sim/params.hpp"

namespace preylab::bench {
namespace {

constexpr std::uint64_t kBenchSeed = 9;  // the benchmark's default --bench-seed

class ValidatorPower : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto world = load_world(std::string(PREYLAB_SOURCE_DIR) + "/sim/params/default.toml");
    ASSERT_TRUE(world);
    world_ = new sim::WorldParams(*world);
    design_ = new Design;
    design_->sim_runs = 20;  // fewer than the benchmark's 40 to keep the test short
    sim_ = new SimSide(simulate_sim_side(*design_, *world_, 1));
  }
  static void TearDownTestSuite() {
    delete sim_;
    delete design_;
    delete world_;
  }

  static PseudoCase find_case(const std::string& name) {
    for (const PseudoCase& c : standard_cases(*world_)) {
      if (c.name == name)
        return c;
    }
    ADD_FAILURE() << "no case " << name;
    return {};
  }

  // Reduced resample counts: the verdict logic is the same, only the Monte Carlo is shorter.
  static analysis::ValidationOptions options() {
    analysis::ValidationOptions o;
    o.analysis.seed = 1;
    o.analysis.resamples = 2000;
    o.analysis.exact_max_pairs = 12;
    o.power_replicates = 20;
    o.power_resamples = 200;
    o.bootstrap = 200;
    o.histogram_permutations = 200;
    return o;
  }

  static analysis::Verdict verdict(const std::string& name, int replicate, int n) {
    const std::vector<int> subset = session_replicates(kBenchSeed, replicate, design_->sim_runs, n);
    const std::vector<core::Run> session = emulate_session(
        *design_, *sim_, find_case(name), subset, replicate_lab_seed(kBenchSeed, replicate));
    EXPECT_EQ(session.size(), 2u * 3 * static_cast<std::size_t>(n));
    for (const core::Run& run : session) {
      EXPECT_EQ(run.source, core::RunSource::real);
      EXPECT_TRUE(run.emulated);
    }
    return overall_verdict(*sim_, session, options());
  }

  static sim::WorldParams* world_;
  static Design* design_;
  static SimSide* sim_;
};

sim::WorldParams* ValidatorPower::world_ = nullptr;
Design* ValidatorPower::design_ = nullptr;
SimSide* ValidatorPower::sim_ = nullptr;

// The decision-agreement verdicts before issue 9's level and effect checks called this equal
// world contradicted (replicate 1, N = 10; the benchmark's "before" table: 25 % at N = 10).
TEST_F(ValidatorPower, EqualWorldIsNotContradicted) {
  for (int replicate : {0, 1}) {
    for (int n : {5, 10}) {
      EXPECT_NE(verdict("equal", replicate, n), analysis::Verdict::contradicted)
          << "replicate " << replicate << ", N = " << n;
    }
  }
}

// One look at N = 10 (the anytime design cannot decide anything at 5 lab runs per cell:
// docs/validation.md, "What 5 lab runs per cell can decide").
TEST_F(ValidatorPower, SwappedLabelsAreContradicted) {
  for (int replicate : {0, 1}) {
    EXPECT_EQ(verdict("swapped", replicate, 10), analysis::Verdict::contradicted)
        << "replicate " << replicate;
  }
}

TEST_F(ValidatorPower, SessionsAreReproducibleAndNested) {
  const std::vector<int> ten = session_replicates(kBenchSeed, 3, 40, 10);
  const std::vector<int> five = session_replicates(kBenchSeed, 3, 40, 5);
  EXPECT_EQ(std::vector<int>(ten.begin(), ten.begin() + 5), five);
  EXPECT_NE(session_replicates(kBenchSeed, 4, 40, 10), ten);
  EXPECT_NE(replicate_lab_seed(kBenchSeed, 3), replicate_lab_seed(kBenchSeed, 4));
  // The equal world moves nothing on average (its mean cell shift is about 1–2 pp of noise
  // at N = 5); the rotated labels move some cell far (benchmark: ≈ 50 % in efficiency).
  const std::vector<int> subset = session_replicates(kBenchSeed, 0, design_->sim_runs, 5);
  const Shift shift =
      measure_shift(*sim_, emulate_session(*design_, *sim_, find_case("equal"), subset,
                                           replicate_lab_seed(kBenchSeed, 0)));
  EXPECT_LT(std::abs(shift.capture_pp), 5.0);
  const Shift swapped =
      measure_shift(*sim_, emulate_session(*design_, *sim_, find_case("swapped"), subset,
                                           replicate_lab_seed(kBenchSeed, 0)));
  EXPECT_GT(swapped.max_abs_efficiency_percent, 15.0);
}

TEST_F(ValidatorPower, RecordLossCasesShareTheSimulationExactly) {
  // The benchmark simulates the equal world once and re-emulates only the downloads for the
  // record-loss cases; that must give the runs a campaign with that lab world would give.
  const std::vector<int> subset = session_replicates(kBenchSeed, 2, design_->sim_runs, 2);
  const std::uint64_t lab_seed = replicate_lab_seed(kBenchSeed, 2);
  const PseudoCase lossy = find_case("loss-0.15");
  ASSERT_TRUE(same_simulated_world(find_case("equal").lab, lossy.lab));
  EXPECT_FALSE(same_simulated_world(find_case("equal").lab, find_case("slower-10").lab));
  const SimulatedSession shared =
      simulate_session(*design_, *sim_, find_case("equal").lab, subset, lab_seed);
  const std::vector<core::Run> reused = import_session(*design_, *sim_, shared, lossy);
  const std::vector<core::Run> direct = emulate_session(*design_, *sim_, lossy, subset, lab_seed);
  ASSERT_EQ(reused.size(), direct.size());
  std::size_t lost = 0;
  for (std::size_t i = 0; i < direct.size(); ++i) {
    EXPECT_EQ(reused[i].id, direct[i].id);
    ASSERT_EQ(reused[i].events.size(), direct[i].events.size()) << direct[i].id;
    for (std::size_t e = 0; e < direct[i].events.size(); ++e) {
      EXPECT_EQ(reused[i].events[e].t_ms, direct[i].events[e].t_ms);
      EXPECT_EQ(reused[i].events[e].kind, direct[i].events[e].kind);
    }
    lost += shared.runs[i].world_run.events.size() - direct[i].events.size();
  }
  EXPECT_GT(lost, 0u);  // records were lost at 15 %
}

}  // namespace
}  // namespace preylab::bench
