// End-to-end checks of `synth` on tiny scenes: folder layout, level 1 == sharp, blur = linear
// mean of the GT sub-frames, events/exposures, GT points, determinism. Needs an X display.
#include "core/synth/generator.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "core/common/error.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/events.hpp"
#include "core/io/image.hpp"
#include "core/synth/colour.hpp"
#include "core/synth/renderer.hpp"

namespace {

namespace fs = std::filesystem;
using namespace prism3d::synth;

bool have_display() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}
#define REQUIRE_DISPLAY() \
  if (!have_display()) GTEST_SKIP() << "no DISPLAY: run under xvfb-run -a -s \"-screen 0 1280x800x24\""

SynthOptions tiny(const fs::path& out) {
  SynthOptions o;
  o.out = out;
  o.preset = "object";
  o.views = 3;
  o.subframes = 5;
  o.levels = {1, 3, 5};
  o.test_views = 1;
  o.width = 64;
  o.height = 48;
  o.supersample = 1;
  o.texture_size = 128;
  o.points = 300;
  o.events = true;
  o.events_txt = true;
  o.seed = 5;
  o.shake_rot_deg = 3.0;
  o.shake_trans = 0.04;
  return o;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const fs::path& scene_dir() {
  static const fs::path dir = [] {
    // One folder per process: ctest runs each test in its own process, possibly in parallel.
    const fs::path d = fs::path(PRISM3D_BINARY_DIR) / ("test_synth_a_" + std::to_string(::getpid()));
    fs::remove_all(d);
    generate(tiny(d));
    return d;
  }();
  return dir;
}

struct Cleanup {
  ~Cleanup() {
    std::error_code ec;
    fs::remove_all(fs::path(PRISM3D_BINARY_DIR) / ("test_synth_a_" + std::to_string(::getpid())), ec);
  }
} cleanup;

TEST(Synth, FolderLayoutIsComplete) {
  REQUIRE_DISPLAY();
  for (int L : {1, 3, 5}) {
    const fs::path f = scene_dir() / ("object_L" + std::to_string(L));
    for (const char* rel :
         {"images/view_000.png", "images/view_002.png", "gt/sharp/view_001.png", "gt/sparse/cameras.txt",
          "gt/sparse/images.txt", "gt/sparse/points3D.txt", "gt/subframes.txt", "gt/test/images/test_000.png",
          "gt/test/sparse/images.txt", "scene.json", "events/events.txt", "events/events.h5", "events/exposures.txt"})
      EXPECT_TRUE(fs::exists(f / rel)) << f / rel;
    const std::string json = slurp(f / "scene.json");
    EXPECT_NE(json.find("\"blur_level\": " + std::to_string(L)), std::string::npos) << json;
    EXPECT_NE(json.find("CC0 procedural"), std::string::npos);
    const auto model = prism3d::io::read_colmap_model(f / "gt" / "sparse");
    EXPECT_EQ(model.images.size(), 3u);
    EXPECT_EQ(model.cameras.at(1).model, prism3d::math::CameraModel::kPinhole);
  }
}

TEST(Synth, LevelOneIsTheSharpFrame) {
  REQUIRE_DISPLAY();
  const fs::path f = scene_dir() / "object_L1";
  for (const char* n : {"view_000.png", "view_001.png", "view_002.png"})
    EXPECT_EQ(slurp(f / "images" / n), slurp(f / "gt" / "sharp" / n)) << n;
  // A blurred level differs from the sharp frame.
  const auto blurred = prism3d::io::read_image(scene_dir() / "object_L5" / "images" / "view_000.png");
  const auto sharp = prism3d::io::read_image(f / "gt" / "sharp" / "view_000.png");
  double diff = 0;
  for (size_t i = 0; i < sharp.data.size(); ++i) diff += std::fabs(sharp.data[i] - blurred.data[i]);
  EXPECT_GT(diff / sharp.data.size(), 0.005);
}

TEST(Synth, BlurIsTheLinearMeanOfTheGroundTruthSubframes) {
  REQUIRE_DISPLAY();
  const fs::path f = scene_dir() / "object_L5";
  const auto model = prism3d::io::read_colmap_model(f / "gt" / "sparse");
  const auto& cam = model.cameras.at(1);
  Intrinsics K{64, 48, cam.params[0], cam.params[1], cam.params[2], cam.params[3]};
  Scene scene = make_preset("object", 5, 128);
  SceneRenderer r(scene, 64, 48, 1);
  std::ifstream in(f / "gt" / "subframes.txt");
  std::string name;
  double u, tx, ty, tz, qx, qy, qz, qw;
  std::vector<prism3d::io::Image> frames;
  std::vector<double> us;
  while (in >> name >> u >> tx >> ty >> tz >> qx >> qy >> qz >> qw) {
    if (name != "view_001.png") continue;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(tx, ty, tz);
    frames.push_back(r.render(K, T).linear);
    us.push_back(u);
  }
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_DOUBLE_EQ(us.front(), 0.0);
  EXPECT_DOUBLE_EQ(us.back(), 1.0);
  std::vector<const prism3d::io::Image*> ptrs;
  for (const auto& fr : frames) ptrs.push_back(&fr);
  const auto expected = to_srgb(mean_image(ptrs));
  const auto got = prism3d::io::read_image(f / "images" / "view_001.png");
  // Averaging in sRGB instead would differ by far more than this on textured edges.
  double worst = 0, srgb_mean_err = 0;
  for (size_t i = 0; i < got.data.size(); ++i)
    worst = std::max(worst, double(std::fabs(got.data[i] - expected.data[i])));
  EXPECT_LT(worst, 1.5 / 255.0);
  const auto srgb = [&] {
    std::vector<prism3d::io::Image> s;
    for (const auto& fr : frames) s.push_back(to_srgb(fr));
    std::vector<const prism3d::io::Image*> p;
    for (const auto& x : s) p.push_back(&x);
    return mean_image(p);
  }();
  for (size_t i = 0; i < got.data.size(); ++i)
    srgb_mean_err = std::max(srgb_mean_err, double(std::fabs(got.data[i] - srgb.data[i])));
  EXPECT_GT(srgb_mean_err, worst);
}

TEST(Synth, EventsAndExposuresCoverTheLevelWindow) {
  REQUIRE_DISPLAY();
  const auto ev = prism3d::io::read_events(scene_dir() / "object_L1" / "events" / "events.h5");
  EXPECT_GT(ev.size(), 100u);
  const auto e1 = prism3d::io::read_exposures(scene_dir() / "object_L1" / "events" / "exposures.txt");
  const auto e5 = prism3d::io::read_exposures(scene_dir() / "object_L5" / "events" / "exposures.txt");
  ASSERT_EQ(e1.size(), 3u);
  ASSERT_EQ(e5.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_DOUBLE_EQ(e1[k].t_start, e1[k].t_end);  // sharp: zero-length exposure
    EXPECT_NEAR(e5[k].t_end - e5[k].t_start, 0.1, 1e-9);
    EXPECT_NEAR(e1[k].t_start, 0.5 * (e5[k].t_start + e5[k].t_end), 1e-9);
  }
  for (size_t i = 0; i < ev.size(); ++i) {
    bool inside = false;
    for (const auto& e : e5) inside |= ev.t[i] >= e.t_start - 1e-6 && ev.t[i] <= e.t_end + 1e-6;
    ASSERT_TRUE(inside) << "event " << i << " at " << ev.t[i] << " outside every burst";
  }
}

TEST(Synth, GroundTruthPointsProjectOntoTheirObservations) {
  REQUIRE_DISPLAY();
  const auto m = prism3d::io::read_colmap_model(scene_dir() / "object_L3" / "gt" / "sparse");
  ASSERT_GT(m.points.size(), 50u);
  const auto& c = m.cameras.at(1).params;
  for (const auto& [id, p] : m.points) {
    ASSERT_GE(p.track.size(), 2u);
    for (const auto& t : p.track) {
      const auto& im = m.images.at(t.image_id);
      const Eigen::Quaterniond q(im.qvec[0], im.qvec[1], im.qvec[2], im.qvec[3]);
      const Eigen::Vector3d pc = q.toRotationMatrix() * p.xyz + im.tvec;
      const Eigen::Vector2d uv(c[0] * pc.x() / pc.z() + c[2], c[1] * pc.y() / pc.z() + c[3]);
      ASSERT_LT((uv - im.xys.at(t.point2d_idx)).norm(), 1e-3);
      ASSERT_EQ(im.point3d_ids.at(t.point2d_idx), static_cast<std::int64_t>(id));
    }
  }
}

TEST(Synth, SameSeedGivesIdenticalFiles) {
  REQUIRE_DISPLAY();
  const fs::path b = fs::path(PRISM3D_BINARY_DIR) / ("test_synth_b_" + std::to_string(::getpid()));
  fs::remove_all(b);
  generate(tiny(b));
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(scene_dir())) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), scene_dir());
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    if (rel.extension() == ".h5") {
      // HDF5 files carry library metadata that need not be byte-stable: compare the events.
      const auto ea = prism3d::io::read_events(e.path()), eb = prism3d::io::read_events(b / rel);
      EXPECT_TRUE(ea.t == eb.t && ea.x == eb.x && ea.y == eb.y && ea.p == eb.p) << rel;
    } else {
      EXPECT_TRUE(slurp(e.path()) == slurp(b / rel)) << rel;
    }
    ++files;
  }
  EXPECT_GT(files, 30u);
  fs::remove_all(b);
}

TEST(Synth, RejectsBadOptions) {
  SynthOptions o = tiny("unused");
  o.levels = {2};
  EXPECT_THROW(generate(o), prism3d::Error);
  o = tiny("unused");
  o.subframes = 4;
  EXPECT_THROW(generate(o), prism3d::Error);
}

}  // namespace
