#include "app/cli/commands.hpp"

#include <iostream>

namespace preylab::app {

void reject(const std::vector<core::Diagnostic>& errors, const std::string& summary) {
  for (const core::Diagnostic& d : errors)
    std::cerr << d.to_string() << '\n';
  throw CommandFailure(kExitInputRejected, summary);
}

}  // namespace preylab::app
