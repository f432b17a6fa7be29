#pragma once
// The tool's version texts and the schema version of its JSON documents, in one place.
// kVersion and kGitHash are generated at configure time (cmake/version.hpp.in).
#include <string>

#include "preylab/version.hpp"

namespace preylab::core {

// `schema_version` of every JSON document the tool prints or writes (docs/results-json.md): a
// change that removes or renames a key increments it; adding keys does not.
inline constexpr int kJsonSchemaVersion = 1;

// "preylab 0.9.0 (git abc1234)": --version, provenance of imports, reports and plans.
[[nodiscard]] inline std::string tool_version() {
  return std::string("preylab ") + preylab::kVersion + " (git " + preylab::kGitHash + ")";
}

}  // namespace preylab::core
