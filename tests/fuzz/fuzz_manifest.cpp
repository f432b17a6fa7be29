// libFuzzer target of parse_manifest (see CMakeLists.txt).
#include "parsers/formats.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace preylab::parsers;
  preylab::fuzz::check_round_trip(
      preylab::fuzz::as_text(data, size),
      [](std::istream& in) { return parse_manifest(in, "fuzz.toml"); },
      [](std::ostream& out, const LabSession& value) { write_manifest(out, value); });
  return 0;
}
