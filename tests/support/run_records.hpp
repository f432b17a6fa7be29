#pragma once
// Synthetic analysis::RunRecords for the analysis tests, built directly (no study, no parser):
// a record carries what the analysis reads, each test sets the metrics it draws. Lab runs are
// emulated: the project's tests have no real robots.
#include <optional>
#include <string>

#include "analysis/analysis.hpp"

namespace preylab::test_support {

// Run id "<source>:<setup>:<strategy>:<instance>", then ":<copy>" when given.
inline analysis::RunRecord run_record(core::RunSource source, const core::Setup& setup,
                                      const std::string& strategy, const std::string& instance_id,
                                      std::optional<int> copy = std::nullopt) {
  analysis::RunRecord r;
  r.source = source;
  r.emulated = source == core::RunSource::real;
  r.setup = setup;
  r.strategy = strategy;
  r.instance_id = instance_id;
  r.run_id = core::to_string(source) + ":" + setup.key() + ":" + strategy + ":" + instance_id;
  if (copy)
    r.run_id += ":" + std::to_string(*copy);
  return r;
}

}  // namespace preylab::test_support
