#pragma once
// One specialization histogram of a setup for a paper, as `preylab histogram` draws it: the
// axis shared by every strategy and source of the setup, whatever is drawn; the strategies in
// one row for one source, sim and lab side by side (as fractions of robots) for both.
// Shared by the CLI's `histogram` command and the desktop app's histogram figures, so an export
// from either is the same file for the same options.
#include <string>
#include <vector>

#include "analysis/analysis.hpp"
#include "analysis/histogram.hpp"
#include "app/report/figures.hpp"

namespace preylab::report {

struct HistogramExport {
  HistogramFigure figure;
  std::vector<analysis::Histogram> histograms;  // for analysis::histogram_table, in panel order
};

// `source`: "sim", "real" or "both"; `strategies`: the ones to draw (empty: all). Lab runs are
// named by source_label (never "real" for emulated runs). Throws std::invalid_argument when no
// valid run of the setup matches.
[[nodiscard]] HistogramExport histogram_export(const analysis::StudyData& data,
                                               const core::Setup& setup, const std::string& source,
                                               const std::vector<std::string>& strategies,
                                               const analysis::HistogramOptions& options);

}  // namespace preylab::report
