#pragma once
// Internal to analysis/: the matched cells of a scope and the small helpers that the exact
// checks (sim_real_checks.cpp) and the fixed design's members (fixed_design.cpp) share, so both
// match cells, derive seeds and forecast runs the same way. Not an API: include it only from
// analysis/*.cpp.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/sim_real_checks.hpp"
#include "core/hashing.hpp"

namespace preylab::analysis::detail {

// A seed per named check, so each result depends only on (seed, label), not on the order the
// checks run in: core::derive_check_seed (core/hashing.hpp, its one home).
[[nodiscard]] constexpr std::uint64_t check_seed(std::uint64_t seed, std::string_view label) {
  return core::derive_check_seed(seed, label);
}

// One matched cell: one strategy on one instance of one setup, in both sources.
struct Cell {
  int strategy = 0;          // index into the scope's strategy list
  std::string instance_key;  // "SETUP|INSTANCE"
  std::vector<double> real, sim;
  int emulated = 0;  // emulated runs among `real`
};

struct ScopeCells {
  std::vector<core::StrategyId> strategies;
  std::vector<Cell> cells;  // sorted by (strategy, instance)
  int unmatched_real_runs = 0;
};

// The cells of the scope's setups with a finite metric value in both sources.
[[nodiscard]] ScopeCells match_cells(const StudyData& data, const Scope& scope, Metric metric);

// The cells of strategies a and b on the same instance, by instance key ascending.
struct CellPair {
  const Cell* a = nullptr;
  const Cell* b = nullptr;
};
[[nodiscard]] std::vector<CellPair> matched_pairs(const ScopeCells& matched, int a, int b);

// Mean; NaN when empty.
[[nodiscard]] double mean_of(const std::vector<double>& values);

// Lab runs per cell for 80 % power of TOST at ±margin (normal approximation, Chow, Shao &
// Wang 2008 §3.2), at least the 5 cells an exact sign-flip TOST needs to reach 0.05 and one
// more per cell than now; the differences are spread over `setups` setups. nullopt when fewer
// than 2 differences or no positive margin.
[[nodiscard]] std::optional<int> runs_for_equivalence(const std::vector<double>& differences,
                                                      double margin, double alpha, int setups);

}  // namespace preylab::analysis::detail
