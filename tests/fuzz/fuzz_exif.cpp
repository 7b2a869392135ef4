// libFuzzer target: the EXIF focal-length reader on JPEG bytes (APP1 -> TIFF IFD0 -> Exif IFD).
// It never throws: any exception, sanitizer report or non-finite / non-positive focal is a crash.
#include <cmath>
#include <cstdlib>

#include "core/sfm/exif.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const auto f = prism3d::sfm::focal_from_exif_bytes(data, size, 1200, 800);
  if (f && !(std::isfinite(*f) && *f > 0)) std::abort();
  return 0;
}
