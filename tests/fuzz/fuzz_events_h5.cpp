// libFuzzer target: DSEC-like events.h5 reader (HDF5 C library on a scratch file), in this
// process so that the parser's coverage guides the search (read_events runs it in a child).
#include "core/common/error.hpp"
#include "core/io/events_h5.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  const auto p = fuzz::write_scratch("events.h5", fuzz::as_view(data, size));
  try {
    io::read_events_h5_in_process(p);
  } catch (const Error&) {
  }
  return 0;
}
