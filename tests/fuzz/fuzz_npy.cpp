// libFuzzer target: .npy reader.
#include "core/common/error.hpp"
#include "core/io/npy.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  const auto p = fuzz::write_scratch("in.npy", fuzz::as_view(data, size));
  try {
    io::read_npy(p);
  } catch (const Error&) {
  }
  return 0;
}
