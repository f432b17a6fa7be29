#pragma once
// The one table of the built-in strategies' parameter kinds. It lives in core because both the
// parsers (a log without a parameter_kind line) and the simulator's registry need it, and parsers
// may not depend on sim.
#include <optional>
#include <string_view>
#include <utility>

#include "core/model.hpp"

namespace preylab::core {

inline constexpr std::pair<std::string_view, ParameterKind> kBuiltInStrategyKinds[] = {
    {"labella", ParameterKind::leave_probability_per_s},  // P_l per second
    {"alliance", ParameterKind::rest_time_s},             // task_time
    {"li", ParameterKind::rest_time_s},                   // WINT
    {"fixed", ParameterKind::rest_time_s},                // constant rest
};

// The kind of a built-in strategy's parameter; nullopt for any other id.
[[nodiscard]] std::optional<ParameterKind> builtin_parameter_kind(std::string_view strategy);

}  // namespace preylab::core
