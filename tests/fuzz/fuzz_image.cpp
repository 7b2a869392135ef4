// libFuzzer target: image header reader (own PNG/JPEG marker walk) and the OpenCV decode path.
// The first byte picks the extension, so that both .png and .jpg names are exercised.
#include "core/common/error.hpp"
#include "core/io/image.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  if (size == 0) return 0;
  const char* name = (data[0] & 1) ? "in.jpg" : "in.png";
  const auto p = fuzz::write_scratch(name, fuzz::as_view(data + 1, size - 1));
  try {
    io::read_image_size(p);
  } catch (const Error&) {
  }
  try {
    io::read_image(p);
  } catch (const Error&) {
  }
  return 0;
}
