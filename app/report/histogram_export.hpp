#pragma once
// One specialization histogram of a setup for a paper, as `preylab histogram` draws it (the
// histograms themselves: usecases::histogram). Shared by the CLI's `histogram` command and the
// desktop app's histogram figures, so an export from either is the same file for the same options.
#include "analysis/analysis.hpp"
#include "analysis/histogram.hpp"
#include "app/report/figures.hpp"
#include "usecases/histogram.hpp"

namespace preylab::report {

// The figure of a histogram use case's result (usecases::histogram): the strategies in one row
// for one source, sim and lab side by side (as fractions of robots) for both; colours by the
// strategy's place in the study. Lab runs are named by source_label (never "real" for emulated
// runs).
[[nodiscard]] HistogramFigure histogram_figure(const usecases::HistogramResult& result,
                                               const analysis::StudyData& data);

}  // namespace preylab::report
