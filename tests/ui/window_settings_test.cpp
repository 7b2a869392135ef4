// The studio window's size: fitted to the monitor's work area, remembered across runs in a
// settings file (atomic, a broken one ignored), proved on real windows in a private Xvfb screen
// smaller than the default size (skipped without xvfb-run or the prism3d binary).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "app/context/window_settings.hpp"
#include "core/io/image.hpp"
#include "core/io/ply.hpp"
#include "tests/ui/test_scene.hpp"

namespace prism3d::app {
namespace {
namespace fs = std::filesystem;

TEST(WindowSettings, FitKeepsTheAspectInsideTheWorkArea) {
  EXPECT_EQ(fit_window_size({1280, 800}, {0, 0, 1920, 1080}), (WindowSize{1280, 800}));
  const WindowSize small = fit_window_size({1280, 800}, {0, 0, 1024, 600});
  EXPECT_LE(small.width, 1024);
  EXPECT_LE(small.height, 600 * 0.92 + 1);
  EXPECT_NEAR(double(small.width) / small.height, 1.6, 0.01);
  const WindowSize hidpi = fit_window_size({2560, 1600}, {0, 30, 2560, 1410});  // 200 %, a task bar
  EXPECT_LE(hidpi.height, 1410);
  EXPECT_NEAR(double(hidpi.width) / hidpi.height, 1.6, 0.01);
  EXPECT_EQ(fit_window_size({300, 200}, {0, 0, 1920, 1080}), (WindowSize{480, 320}));  // not uselessly small
  EXPECT_EQ(fit_window_size({1280, 800}, {}), (WindowSize{1280, 800}));                // no monitor known
}

TEST(WindowSettings, SizeRoundTripsAndABrokenFileIsIgnored) {
  const fs::path dir = fs::path(PRISM3D_BINARY_DIR) / "ui_window_settings";
  fs::remove_all(dir);
  EXPECT_FALSE(read_window_size(dir / "studio.json"));
  write_window_size(dir / "sub" / "studio.json", {900, 640});
  EXPECT_EQ(read_window_size(dir / "sub" / "studio.json"), (WindowSize{900, 640}));
  for (const char* bad : {"{", R"({"width": 900})", R"({"width": 5, "height": 5})", R"([1, 2])"}) {
    std::ofstream(dir / "bad.json") << bad;
    EXPECT_FALSE(read_window_size(dir / "bad.json")) << bad;
  }
  ::setenv("XDG_CONFIG_HOME", dir.c_str(), 1);
  EXPECT_EQ(studio_settings_path(), dir / "prism3d" / "studio.json");
  ::unsetenv("XDG_CONFIG_HOME");
}

bool have(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

TEST(WindowSettings, TheWindowFitsASmallScreenAndReopensAtItsLastSize) {
  const auto exe = fs::path(PRISM3D_BINARY_DIR) / "app" / "prism3d";
  if (!fs::exists(exe) || !have("xvfb-run") || !have("Xvfb")) GTEST_SKIP() << "needs xvfb-run and " << exe;
  const fs::path dir = fs::path(PRISM3D_BINARY_DIR) / "ui_window_fit";
  fs::remove_all(dir);
  fs::create_directories(dir);
  io::write_gaussian_ply(dir / "scene.ply", ui::test::make_scene(100, 3));
  const fs::path settings = dir / "config" / "prism3d" / "studio.json";
  // A 1000 x 640 screen (no window manager: the work area is the screen).
  auto open = [&](const std::string& png) {
    const std::string cmd = "XDG_CONFIG_HOME=" + (dir / "config").string() +
                            " xvfb-run -a -s '-screen 0 1000x640x24' " + exe.string() + " view " +
                            (dir / "scene.ply").string() + " --backend window --frames 3 --screenshot " +
                            (dir / png).string() + " > " + (dir / "log.txt").string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return io::read_image_size(dir / png);
  };
  const io::ImageSize first = open("first.png");
  const WindowSize want = fit_window_size(kDefaultWindowSize, {0, 0, 1000, 640});
  EXPECT_EQ(first.width, want.width);
  EXPECT_EQ(first.height, want.height);
  EXPECT_LT(first.width, 1000);
  ASSERT_TRUE(read_window_size(settings));
  EXPECT_EQ(*read_window_size(settings), want);  // remembered on close
  write_window_size(settings, {700, 450});       // as if the user had resized it
  const io::ImageSize second = open("second.png");
  EXPECT_EQ(second.width, 700);
  EXPECT_EQ(second.height, 450);
  write_window_size(settings, {3000, 2000});  // remembered on a bigger screen
  const io::ImageSize third = open("third.png");
  EXPECT_EQ(third.width, fit_window_size({3000, 2000}, {0, 0, 1000, 640}).width);
  EXPECT_LE(third.height, 640);
}

}  // namespace
}  // namespace prism3d::app
