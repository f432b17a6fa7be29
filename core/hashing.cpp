#include "core/hashing.hpp"

#include <cstdio>

namespace preylab::core {

std::string fnv1a_64_hex(std::string_view text) {
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(fnv1a_64(text)));
  return out;
}

}  // namespace preylab::core
