#include "core/strategy_kinds.hpp"

namespace preylab::core {

std::optional<ParameterKind> builtin_parameter_kind(std::string_view strategy) {
  for (const auto& [id, kind] : kBuiltInStrategyKinds) {
    if (id == strategy)
      return kind;
  }
  return std::nullopt;
}

}  // namespace preylab::core
