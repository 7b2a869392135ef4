// libFuzzer target: 3DGS PLY reader (binary little-endian and ASCII).
#include "core/common/error.hpp"
#include "core/io/ply.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  const auto p = fuzz::write_scratch("in.ply", fuzz::as_view(data, size));
  try {
    io::read_gaussian_ply(p);
  } catch (const Error&) {
  }
  return 0;
}
