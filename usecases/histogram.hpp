#pragma once
// `preylab histogram` and the desktop app's histogram figures: one setup's specialization
// histograms for a paper. The axis is shared by every strategy and source of the setup, whatever
// is drawn; app/report turns the result into a figure (report::histogram_figure).
#include <optional>
#include <vector>

#include "analysis/analysis.hpp"
#include "analysis/histogram.hpp"
#include "core/diagnostic.hpp"
#include "core/model.hpp"

namespace preylab::usecases {

struct HistogramRequest {
  core::Setup setup;
  // The source drawn; none = both, i.e. every source with runs of the setup.
  std::optional<core::RunSource> source;
  std::vector<core::StrategyId> strategies;  // the strategies drawn; empty = all
  analysis::HistogramOptions options;
};

struct HistogramResult {
  analysis::HistogramAxis axis;
  // The sources drawn (sim before real): one source, or both side by side.
  std::vector<core::RunSource> sources;
  // One per strategy drawn (sorted) and source, strategy-major: the panels' order.
  std::vector<analysis::Histogram> histograms;
};

// Fails (rejected input) when no valid run of the setup matches the request.
[[nodiscard]] core::Expected<HistogramResult> histogram(const analysis::StudyData& data,
                                                        const HistogramRequest& request);

}  // namespace preylab::usecases
