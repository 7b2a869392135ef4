#pragma once
// Golden PNGs in tests/ui/data/. A missing golden (or PRISM3D_UPDATE_GOLDENS=1) writes the
// current picture there and fails, so a new golden is always looked at before it is committed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/io/image.hpp"
#include "tests/ui/test_scene.hpp"

namespace prism3d::ui::test {

inline std::filesystem::path golden_dir() { return std::filesystem::path(PRISM3D_TESTS_DIR) / "ui" / "data"; }

// Tolerance of every golden comparison (8-bit images): mean abs < 2/255, 99th pct < 8/255.
inline void expect_matches_golden(const io::Image& img, const std::string& name) {
  const auto path = golden_dir() / name;
  const char* update = std::getenv("PRISM3D_UPDATE_GOLDENS");
  if (!std::filesystem::exists(path) || (update && std::string(update) == "1")) {
    io::write_image(path, img);
    FAIL() << "wrote golden " << path << "; look at it, then rerun";
  }
  const io::Image golden = io::read_image(path);
  ASSERT_EQ(golden.width, img.width);
  ASSERT_EQ(golden.height, img.height);
  const ImageDiff d = compare(img, golden);
  std::printf("golden %s: mean %.5f p99 %.5f max %.5f\n", name.c_str(), d.mean_abs, d.p99, d.max_abs);
  const bool ok = d.mean_abs < 2.0 / 255 && d.p99 < 8.0 / 255;
  if (!ok) io::write_image(std::filesystem::path(PRISM3D_BINARY_DIR) / ("failed_" + name), img);
  EXPECT_LT(d.mean_abs, 2.0 / 255) << name;
  EXPECT_LT(d.p99, 8.0 / 255) << name;
}

}  // namespace prism3d::ui::test
