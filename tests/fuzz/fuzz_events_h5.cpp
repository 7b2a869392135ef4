// libFuzzer target: DSEC-like events.h5 reader (HDF5 C library on a scratch file).
#include "core/common/error.hpp"
#include "core/io/events.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  const auto p = fuzz::write_scratch("events.h5", fuzz::as_view(data, size));
  try {
    io::read_events(p);
  } catch (const Error&) {
  }
  return 0;
}
