#include "stats/common.hpp"

#include "stats/rng.hpp"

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
