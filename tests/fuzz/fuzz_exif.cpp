// libFuzzer target: the EXIF reader on JPEG bytes (APP1 -> TIFF IFD0 -> Exif IFD) and the focal
// prior made from what it read. Neither throws: any exception, sanitizer report, orientation out
// of 1..8, or non-finite / non-positive focal is a crash.
#include <cmath>
#include <cstdlib>

#include "core/io/exif.hpp"
#include "core/sfm/exif.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const prism3d::io::ExifInfo exif = prism3d::io::read_exif(data, size);
  if (exif.orientation < 1 || exif.orientation > 8) std::abort();
  for (const auto& [w, h] : {std::pair{1200, 800}, std::pair{800, 1200}}) {
    const auto f = prism3d::sfm::focal_prior(exif, w, h);
    if (f && !(std::isfinite(f->px) && f->px > 0)) std::abort();
  }
  return 0;
}
