// libFuzzer target of parse_events_csv (see CMakeLists.txt).
#include "parsers/formats.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace preylab::parsers;
  preylab::fuzz::check_round_trip(
      preylab::fuzz::as_text(data, size),
      [](std::istream& in) { return parse_events_csv(in, "fuzz.csv"); },
      [](std::ostream& out, const std::vector<preylab::core::Run>& value) {
        write_events_csv(out, value);
      });
  return 0;
}
