#include "app/cli/commands.hpp"

#include <iostream>

namespace preylab::app {

void reject(const std::vector<core::Diagnostic>& errors, const std::string& summary) {
  for (const core::Diagnostic& d : errors)
    std::cerr << d.to_string() << '\n';
  throw CommandFailure(kExitInputRejected, summary);
}

void reject_failure(const std::vector<core::Diagnostic>& failure) {
  if (failure.empty())
    throw std::logic_error("reject_failure: a failure without a diagnostic");
  reject({failure.begin(), failure.end() - 1}, failure.back().message);
}

}  // namespace preylab::app
