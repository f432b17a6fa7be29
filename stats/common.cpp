#include "stats/common.hpp"

#include "stats/rng.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace preylab::stats {

std::string_view to_string(Alternative alternative) {
  switch (alternative) {
    case Alternative::greater:
      return "greater";
    case Alternative::less:
      return "less";
    case Alternative::two_sided:
      return "two-sided";
  }
  return "two-sided";
}

std::optional<Alternative> alternative_from_string(std::string_view text) {
  if (text == "greater")
    return Alternative::greater;
  if (text == "less")
    return Alternative::less;
  if (text == "two-sided" || text == "two.sided" || text == "two_sided") {
    return Alternative::two_sided;
  }
  return std::nullopt;
}

std::string_view to_string(Status status) {
  switch (status) {
    case Status::ok:
      return "ok";
    case Status::undefined:
      return "undefined";
    case Status::infeasible:
      return "infeasible";
    case Status::invalid_input:
      return "invalid-input";
  }
  return "invalid-input";
}

void midranks_into(std::span<const double> values, std::span<double> ranks,
                   std::span<std::size_t> order) {
  const std::size_t n = values.size();
  std::iota(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), std::size_t{0});
  // Tied values get the same midrank whatever their order, so an unstable sort is enough.
  std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n),
            [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::size_t start = 0;
  while (start < n) {
    std::size_t end = start + 1;
    while (end < n && values[order[end]] == values[order[start]])
      ++end;
    // Positions start..end-1 (0-based) share the mean of ranks start+1..end.
    const double rank = (static_cast<double>(start + 1) + static_cast<double>(end)) / 2.0;
    for (std::size_t i = start; i < end; ++i)
      ranks[order[i]] = rank;
    start = end;
  }
}

double quantile_sorted(std::span<const double> sorted, double probability) {
  if (sorted.empty())
    return std::numeric_limits<double>::quiet_NaN();
  const double h = (static_cast<double>(sorted.size()) - 1.0) * probability;
  const auto low = static_cast<std::size_t>(std::floor(h));
  const std::size_t high = std::min(low + 1, sorted.size() - 1);
  return sorted[low] + (h - static_cast<double>(low)) * (sorted[high] - sorted[low]);
}

std::uint64_t Xoshiro256::below(std::uint64_t n) {
  // Rejection of the lowest (2^64 mod n) values keeps r % n exactly uniform.
  const std::uint64_t threshold = (0 - n) % n;
  for (;;) {
    const std::uint64_t r = next();
    if (r >= threshold)
      return r % n;
  }
}

}  // namespace preylab::stats
