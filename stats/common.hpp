#pragma once
// Shared vocabulary of the statistics module: data shapes, alternatives, result status.
// stats/ depends on nothing else of preylab and not on Qt (Eigen + Boost.Math only).
#include <Eigen/Core>

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace preylab::stats {

// n blocks (rows) x k treatments (columns). NaN marks a missing cell.
using BlockMatrix = Eigen::MatrixXd;
using Sample = Eigen::VectorXd;

// Direction of a one- or two-tailed test on a paired difference d = a - b.
enum class Alternative {
  greater,    // H1: a tends to be larger than b (upper tail)
  less,       // H1: a tends to be smaller than b (lower tail)
  two_sided,  // twice the smaller one-sided p, capped at 1
};
[[nodiscard]] std::string_view to_string(
    Alternative alternative);  // "greater", "less", "two-sided"
[[nodiscard]] std::optional<Alternative> alternative_from_string(std::string_view text);

// Recoverable outcomes travel in the result (never NaN + stderr): `message` says why. stats/
// cannot include core/, so this is its side of the error rule (core/diagnostic.hpp, "The error
// rule", point 3): the caller decides, once, what a Status other than ok means to its user.
enum class Status {
  ok,
  undefined,      // the statistic is undefined for these data (e.g. all blocks fully tied)
  infeasible,     // the requested method cannot run at this size (e.g. exact Friedman, large n·k)
  invalid_input,  // shapes or values that make no sense (too few blocks, non-finite values)
};
[[nodiscard]] std::string_view to_string(Status status);

// Midranks (1-based, ties averaged) of `values` into `ranks` (same size); `order` is scratch of
// the same size. Allocation-free; the one ranking code of stats/.
void midranks_into(std::span<const double> values, std::span<double> ranks,
                   std::span<std::size_t> order);

// Type-7 quantile (R's default) of values sorted ascending, probability in [0, 1]; NaN if empty.
[[nodiscard]] double quantile_sorted(std::span<const double> sorted, double probability);

}  // namespace preylab::stats
