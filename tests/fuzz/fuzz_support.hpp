#pragma once
// Shared body of the fuzz targets: parse, and when accepted, write back and parse again.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

namespace preylab::fuzz {

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Aborts (a finding for libFuzzer) when a writer's output is not accepted by its own parser.
template <class Parse, class Write>
void check_round_trip(const std::string& text, Parse parse, Write write) {
  std::istringstream in(text);
  auto first = parse(in);
  if (!first.ok())
    return;
  std::stringstream out;
  write(out, *first);
  auto second = parse(out);
  if (!second.ok())
    std::abort();
}

}  // namespace preylab::fuzz
