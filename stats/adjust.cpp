#include "stats/adjust.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace preylab::stats {

std::string_view to_string(AdjustMethod method) {
  switch (method) {
    case AdjustMethod::holm:
      return "holm";
    case AdjustMethod::hochberg:
      return "hochberg";
    case AdjustMethod::bonferroni:
      return "bonferroni";
    case AdjustMethod::holm_sidak:
      return "holm-sidak";
  }
  return "holm";
}

std::optional<AdjustMethod> adjust_method_from_string(std::string_view text) {
  if (text == "holm")
    return AdjustMethod::holm;
  if (text == "hochberg")
    return AdjustMethod::hochberg;
  if (text == "bonferroni")
    return AdjustMethod::bonferroni;
  if (text == "holm-sidak")
    return AdjustMethod::holm_sidak;
  return std::nullopt;
}

void holm_adjust(std::span<const double> p, std::span<double> adjusted,
                 std::span<std::size_t> order) {
  // As R: NaN (NA) entries are left out and do not count in m; ties keep index order.
  std::size_t m = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    adjusted[i] = std::nan("");
    if (!std::isnan(p[i]))
      order[m++] = i;
  }
  const auto present = order.first(m);
  const auto less = [&](std::size_t x, std::size_t y) { return p[x] < p[y]; };
  if (m <= 32) {
    // Stable insertion sort: no temporary buffer for the few p-values of a power-search step.
    for (std::size_t i = 1; i < m; ++i) {
      const std::size_t moving = present[i];
      std::size_t j = i;
      for (; j > 0 && less(moving, present[j - 1]); --j)
        present[j] = present[j - 1];
      present[j] = moving;
    }
  } else {
    std::stable_sort(present.begin(), present.end(), less);
  }
  // pmin(1, cummax((m - i + 1) * p[o]))[ro]
  double running = 0.0;
  for (std::size_t rank = 0; rank < m; ++rank) {
    const std::size_t i = present[rank];
    running = std::max(running, static_cast<double>(m - rank) * p[i]);
    adjusted[i] = std::min(1.0, running);
  }
}

std::vector<double> adjust_p_values(const std::vector<double>& p_values, AdjustMethod method) {
  std::vector<double> adjusted(p_values.size(), std::nan(""));
  // As R: NaN (NA) entries are left out and do not count in m.
  std::vector<std::size_t> present;
  for (std::size_t i = 0; i < p_values.size(); ++i) {
    if (!std::isnan(p_values[i]))
      present.push_back(i);
  }
  const std::size_t m = present.size();
  if (m == 0)
    return adjusted;
  const auto md = static_cast<double>(m);

  // R orders with a stable sort (order() breaks ties by index); so do we.
  auto ascending = present;
  std::stable_sort(ascending.begin(), ascending.end(),
                   [&](std::size_t x, std::size_t y) { return p_values[x] < p_values[y]; });

  switch (method) {
    case AdjustMethod::bonferroni:
      for (std::size_t i : present)
        adjusted[i] = std::min(1.0, md * p_values[i]);
      break;
    case AdjustMethod::holm: {
      std::vector<std::size_t> order(p_values.size());
      holm_adjust(p_values, adjusted, order);
      break;
    }
    case AdjustMethod::holm_sidak: {
      double running = 0.0;
      for (std::size_t rank = 0; rank < m; ++rank) {
        const std::size_t i = ascending[rank];
        const double step = -std::expm1(static_cast<double>(m - rank) * std::log1p(-p_values[i]));
        running = std::max(running, step);
        adjusted[i] = std::min(1.0, running);
      }
      break;
    }
    case AdjustMethod::hochberg: {
      // o <- order(p, decreasing = TRUE); pmin(1, cummin((m + 1 - i) * p[o]))[ro], i = m:1
      auto descending = present;
      std::stable_sort(descending.begin(), descending.end(),
                       [&](std::size_t x, std::size_t y) { return p_values[x] > p_values[y]; });
      double running = 1.0;
      for (std::size_t pos = 0; pos < m; ++pos) {
        const std::size_t i = descending[pos];
        running = std::min(running, static_cast<double>(pos + 1) * p_values[i]);
        adjusted[i] = std::min(1.0, running);
      }
      break;
    }
  }
  return adjusted;
}

}  // namespace preylab::stats
