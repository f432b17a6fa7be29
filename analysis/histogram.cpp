#include "analysis/histogram.hpp"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include "analysis/text.hpp"

namespace preylab::analysis {

int HistogramAxis::bins() const {
  if (!(bin_width_s > 0.0) || !(high_s > low_s))
    return 0;
  return static_cast<int>(std::ceil((high_s - low_s) / bin_width_s - 1e-9));
}

HistogramAxis shared_axis(const std::vector<std::vector<double>>& samples,
                          const HistogramOptions& options) {
  HistogramAxis axis;
  axis.bin_width_s = options.bin_width_s.value_or(20.0);
  axis.low_s = options.low_s.value_or(0.0);
  if (!(axis.bin_width_s > 0.0))
    throw std::invalid_argument("histogram bin width must be > 0");
  if (options.high_s) {
    axis.high_s = *options.high_s;
  } else {
    double largest = 700.0;
    for (const auto& sample : samples) {
      for (double v : sample) {
        if (std::isfinite(v))
          largest = std::max(largest, v);
      }
    }
    axis.high_s =
        axis.low_s + std::ceil((largest - axis.low_s) / axis.bin_width_s) * axis.bin_width_s;
  }
  if (!(axis.high_s > axis.low_s))
    throw std::invalid_argument("histogram range is empty");
  return axis;
}

Histogram bin_values(const std::vector<double>& values, const HistogramAxis& axis) {
  Histogram h;
  h.axis = axis;
  const int bins = axis.bins();
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  for (double v : values) {
    if (!std::isfinite(v))
      continue;
    ++h.robots;
    if (v < axis.low_s) {
      ++h.below_range;
    } else if (v > axis.high_s) {
      ++h.above_range;
    } else {
      const int bin =
          std::min(bins - 1, static_cast<int>(std::floor((v - axis.low_s) / axis.bin_width_s)));
      ++h.counts[static_cast<std::size_t>(bin)];
    }
  }
  return h;
}

}  // namespace preylab::analysis
