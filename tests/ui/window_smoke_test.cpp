// Optional GUI smoke test: `prism3d view --backend window` for a few frames in a real GLFW
// window, saving the back buffer. Skipped without DISPLAY (run it under xvfb-run).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/io/image.hpp"
#include "core/io/ply.hpp"
#include "tests/ui/test_scene.hpp"

namespace prism3d::ui::test {
namespace {

TEST(WindowSmoke, ViewOpensAWindowAndDrawsTheStudio) {
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) GTEST_SKIP() << "DISPLAY unset (run under xvfb-run -a)";
  const auto exe = std::filesystem::path(PRISM3D_BINARY_DIR) / "app" / "prism3d";
  if (!std::filesystem::exists(exe)) GTEST_SKIP() << exe << " not built";
  const auto dir = std::filesystem::path(PRISM3D_BINARY_DIR) / "ui_window_smoke";
  std::filesystem::create_directories(dir);
  io::write_gaussian_ply(dir / "scene.ply", make_scene(200, 3));
  const auto png = dir / "window.png";
  std::filesystem::remove(png);
  const std::string cmd = exe.string() + " view " + (dir / "scene.ply").string() +
                          " --backend window --size 640x400 --frames 4 --screenshot " + png.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const io::Image img = io::read_image(png);
  EXPECT_EQ(img.width, 640);
  EXPECT_EQ(img.height, 400);
  float lo = 1, hi = 0;
  for (float v : img.data) lo = std::min(lo, v), hi = std::max(hi, v);
  EXPECT_GT(hi - lo, 0.3f);
}

}  // namespace
}  // namespace prism3d::ui::test
