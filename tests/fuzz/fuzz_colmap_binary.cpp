// libFuzzer target: COLMAP binary model (cameras.bin, images.bin, points3D.bin packed with kSplit).
#include "core/common/error.hpp"
#include "core/io/colmap_model.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  const auto parts = fuzz::split_parts(fuzz::as_view(data, size), 3);
  const auto dir = fuzz::scratch_dir() / "colmap_bin";
  fuzz::write_scratch("colmap_bin/cameras.bin", parts[0]);
  fuzz::write_scratch("colmap_bin/images.bin", parts[1]);
  fuzz::write_scratch("colmap_bin/points3D.bin", parts[2]);
  try {
    io::read_colmap_model_binary(dir);
  } catch (const Error&) {
  }
  return 0;
}
