// libFuzzer target: events.txt and exposures.txt readers (same input for both).
#include "core/common/error.hpp"
#include "core/io/events.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  const auto p = fuzz::write_scratch("events.txt", fuzz::as_view(data, size));
  try {
    io::read_events(p);
  } catch (const Error&) {
  }
  try {
    io::read_exposures(p);
  } catch (const Error&) {
  }
  return 0;
}
