#pragma once
// Multiple-testing corrections with GNU R's p.adjust semantics: results in input order,
// NaN inputs stay NaN and do not count in m, adjusted values capped at 1.
// Holm is the default everywhere; Holm-Sidak exists only for comparison with statsmodels'
// default (a different method) and is never chosen implicitly.
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace preylab::stats {

enum class AdjustMethod { holm, hochberg, bonferroni, holm_sidak };
[[nodiscard]] std::string_view to_string(AdjustMethod method);  // "holm", ..., "holm-sidak"
[[nodiscard]] std::optional<AdjustMethod> adjust_method_from_string(std::string_view text);

[[nodiscard]] std::vector<double> adjust_p_values(const std::vector<double>& p_values,
                                                  AdjustMethod method = AdjustMethod::holm);

// Allocation-free Holm (the same code adjust_p_values(p, holm) runs): writes the adjusted
// values to `adjusted` (same size as `p`), NaN stays NaN and does not count in m. `order` is
// scratch of at least p.size() entries.
void holm_adjust(std::span<const double> p, std::span<double> adjusted,
                 std::span<std::size_t> order);

}  // namespace preylab::stats
