// libFuzzer target: TUM trajectory reader (run trajectories.tum, the studio's exports).
#include "core/common/error.hpp"
#include "core/io/tum.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  const auto p = fuzz::write_scratch("in.tum", fuzz::as_view(data, size));
  try {
    io::read_tum(p);
  } catch (const Error&) {
  }
  return 0;
}
