#pragma once
// The small blocked designs the simulator's tests run: labella, alliance and li on colonies of
// 2 and 4 robots, campaign seed 2005.
#include <vector>

#include "sim/campaign.hpp"

namespace preylab::test_support {

// duration_ms: each run's length (a few minutes keep the Debug tests quick).
inline sim::CampaignDesign small_campaign(std::vector<double> prey_probabilities, int runs,
                                          core::Millis duration_ms) {
  sim::CampaignDesign design;
  design.colony_sizes = {2, 4};
  design.prey_probabilities = std::move(prey_probabilities);
  design.strategies = {"labella", "alliance", "li"};
  design.runs = runs;
  design.seed = 2005;
  design.duration_ms = duration_ms;
  return design;
}

}  // namespace preylab::test_support
