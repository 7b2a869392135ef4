// libFuzzer target: COLMAP text model (cameras.txt, images.txt, points3D.txt packed with kSplit).
#include "core/common/error.hpp"
#include "core/io/colmap_model.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  const auto parts = fuzz::split_parts(fuzz::as_view(data, size), 3);
  const auto dir = fuzz::scratch_dir() / "colmap_txt";
  fuzz::write_scratch("colmap_txt/cameras.txt", parts[0]);
  fuzz::write_scratch("colmap_txt/images.txt", parts[1]);
  fuzz::write_scratch("colmap_txt/points3D.txt", parts[2]);
  try {
    io::read_colmap_model_text(dir);
  } catch (const Error&) {
  }
  return 0;
}
