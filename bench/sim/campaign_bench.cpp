// The full thesis campaign, timed: 3 sizes x 3 prey probabilities x 3 strategies x 40 runs of
// 3600 s = 1080 runs. Usage: preylab_bench_sim_campaign [threads] [out_dir]
// Without out_dir only simulates; with it, also writes the simulator logs (as `preylab
// simulate` does).
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "sim/campaign.hpp"

int main(int argc, char** argv) {
  using namespace preylab;
  sim::CampaignDesign design;  // defaults = the thesis design
  sim::CampaignOptions options;
  options.threads = argc > 1 ? std::atoi(argv[1]) : 2;
  options.emit = sim::Emit::none;
  if (argc > 2) {
    options.out_dir = argv[2];
    options.emit = sim::Emit::sim;
    std::filesystem::remove_all(options.out_dir);  // time a fresh campaign, not a resume
  }
  const sim::CampaignResult result = sim::run_campaign(design, options);
  // Robot-steps counting every robot at every 100-ms control step, resting ones included.
  double robot_steps_all = 0.0;
  for (const sim::CampaignRow& row : result.rows)
    robot_steps_all += 36000.0 * row.task.setup.colony_size;
  std::printf("runs %zu, threads %d, emit %s\n", result.rows.size(), options.threads,
              options.emit == sim::Emit::none ? "none" : "sim");
  std::printf("wall %.2f s\n", result.wall_s);
  std::printf("simulated seconds per wall second %.0f\n", result.simulated_s / result.wall_s);
  std::printf("active robot-steps %llu, %.3g per wall second\n",
              static_cast<unsigned long long>(result.robot_steps),
              static_cast<double>(result.robot_steps) / result.wall_s);
  std::printf("robot-steps (all robots) %.0f, %.3g per wall second\n", robot_steps_all,
              robot_steps_all / result.wall_s);
  return 0;
}
