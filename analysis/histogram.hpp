#pragma once
// Specialization histograms: the robots' final time-in-nest equivalents (1/P_l, WINT, Task
// Time) binned in seconds on one axis shared by every strategy and source (thesis Figs. 6.8–6.11).
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "core/model.hpp"

namespace preylab::analysis {

struct HistogramAxis {
  double low_s = 0.0;
  double high_s = 700.0;  // covers 1/0.0015 = 667 s, the longest Labella rest
  double bin_width_s = 20.0;
  [[nodiscard]] int bins() const;
  [[nodiscard]] double edge(int i) const { return low_s + bin_width_s * i; }
};

struct HistogramOptions {
  std::optional<double> bin_width_s;  // default 20 s
  std::optional<double> low_s;        // default 0 s
  std::optional<double> high_s;       // default max(700 s, the largest value rounded up to a bin)
};

// One axis for all the samples given, so their histograms compare bin by bin.
[[nodiscard]] HistogramAxis shared_axis(const std::vector<std::vector<double>>& samples,
                                        const HistogramOptions& options);

struct Histogram {
  core::RunSource source = core::RunSource::sim;
  core::Setup setup;
  core::StrategyId strategy;
  HistogramAxis axis;
  std::vector<int> counts;  // bin i holds [edge(i), edge(i+1)); the last bin includes high_s
  int below_range = 0;      // values < low_s (not drawn)
  int above_range = 0;      // values > high_s (not drawn)
  int robots = 0;           // values binned, in range or not
  int runs = 0;             // experiments the robots come from
};

[[nodiscard]] Histogram bin_values(const std::vector<double>& values, const HistogramAxis& axis);

// The tidy CSV of histograms is analysis::histogram_table (results.hpp).

}  // namespace preylab::analysis
