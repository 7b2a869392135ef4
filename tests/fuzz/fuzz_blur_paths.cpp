// libFuzzer target: the per-view blur paths file reader, asked for two names and for none.
// Every path it returns must hold finite, recentred points.
#include <cmath>
#include <cstdlib>

#include "core/common/error.hpp"
#include "core/sfm/blur_paths_file.hpp"
#include "tests/fuzz/fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace prism3d;
  const auto p = fuzz::write_scratch("blur_paths.txt", fuzz::as_view(data, size));
  for (const auto& names : {std::vector<std::string>{"a.png", "b.png"}, std::vector<std::string>{}}) {
    try {
      for (const auto& path : sfm::read_blur_paths(p, names))
        for (const auto& q : path)
          if (!std::isfinite(q.x) || !std::isfinite(q.y)) std::abort();
    } catch (const Error&) {
    }
  }
  return 0;
}
