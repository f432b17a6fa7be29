#pragma once
// Sim's own strategy effects on instance blocks: what sim itself shows, for the sign questions of
// both validation designs.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"

namespace preylab::analysis {

// Sim's a − b per instance block (setup, instance) of the setups (keys) with finite sim values of
// both strategies, each the mean over its runs in the block (the seeds); every sim instance, not
// only those with lab runs; in the order of the blocks' "setup|instance" keys (metric units).
inline std::vector<double> sim_block_effects(const StudyData& data,
                                             const std::vector<std::string>& setups,
                                             const core::StrategyId& a, const core::StrategyId& b,
                                             Metric metric) {
  std::map<std::string, std::array<double, 4>> blocks;  // sum a, n a, sum b, n b
  for (const RunRecord& r : data.runs) {
    if (r.source != core::RunSource::sim || (r.strategy != a && r.strategy != b) ||
        std::find(setups.begin(), setups.end(), r.setup.key()) == setups.end())
      continue;
    const double v = metric_value(r, metric);
    if (!std::isfinite(v))
      continue;
    auto& block = blocks[r.setup.key() + "|" + r.instance_id];
    const std::size_t o = r.strategy == a ? 0 : 2;
    block[o] += v;
    block[o + 1] += 1.0;
  }
  std::vector<double> out;
  for (const auto& [key, block] : blocks) {
    if (block[1] > 0 && block[3] > 0)
      out.push_back(block[0] / block[1] - block[2] / block[3]);
  }
  return out;
}

}  // namespace preylab::analysis
