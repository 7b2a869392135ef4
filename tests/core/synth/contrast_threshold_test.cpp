// The contrast-threshold search on rendered scenes: `synth --events` at two thresholds far apart
// (one far from the simulator's default 0.2), a noisy sensor, a strongly blurred level. The
// estimate must follow the sensor: an energy pinned to one value, or pulled towards the middle of
// its range, fails one of the two. Needs an X display.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "core/events/edi.hpp"
#include "core/synth/generator.hpp"

namespace {

namespace fs = std::filesystem;
using namespace prism3d;

bool have_display() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

// A noisy sensor as `bench edi --noise on` has it: mismatch, per-event noise, refractory period,
// background activity, leak and hot pixels.
synth::SynthOptions scene_options(const fs::path& out, double c) {
  synth::SynthOptions o;
  o.out = out;
  o.preset = "forward";
  o.views = 3;
  o.test_views = 0;
  o.levels = {9};
  o.width = 96;
  o.height = 72;
  o.points = 100;
  o.events = true;
  o.seed = 7;
  o.esim.c_pos = o.esim.c_neg = c;
  o.esim.sigma_mismatch = 0.03;
  o.esim.sigma_noise = 0.03;
  o.esim.refractory_s = 1e-4;
  o.esim.shot_noise_hz = 1.0;
  o.esim.leak_hz = 0.1;
  o.esim.hot_pixel_fraction = 1e-3;
  o.esim.hot_pixel_hz = 20.0;
  o.esim.random_reset_phase = true;
  return o;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

TEST(ContrastThresholdOnRenderedScenes, FollowsTheSensorFromLowToHighThresholds) {
  if (!have_display()) GTEST_SKIP() << "no DISPLAY: run under xvfb-run -a -s \"-screen 0 1280x800x24\"";
  const fs::path root = fs::path(PRISM3D_BINARY_DIR) / ("test_contrast_rendered_" + std::to_string(::getpid()));
  fs::remove_all(root);
  for (const double c_true : {0.15, 0.45}) {
    const fs::path dir = root / ("c" + std::to_string(c_true));
    synth::generate(scene_options(dir, c_true));
    const fs::path scene = dir / "forward_L9";
    events::EdiOptions opt;  // the defaults: --c auto
    std::vector<double> cs;
    for (const auto& img : events::deblur_scene_with_events(scene, opt).images) cs.push_back(img.c);
    ASSERT_EQ(cs.size(), 3u);
    const double m = median(cs);
    EXPECT_NEAR(m, c_true, 0.1 * c_true) << "true c " << c_true;
    for (double c : cs) EXPECT_NEAR(c, c_true, 0.2 * c_true) << "one image, true c " << c_true;
  }
  std::error_code ec;
  fs::remove_all(root, ec);
}

}  // namespace
