// What the studio shows first and how it fits the screen, proved on headless pictures: a run
// opens looking through its first training view; "Frame scene" on a room stands inside it; the
// Images panel shows each view's deblurred PSNR / SSIM from metrics.json, worst first; the
// content scale (HiDPI) scales text and panels.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "core/io/ply.hpp"
#include "core/io/tum.hpp"
#include "core/math/camera_path.hpp"
#include "tests/ui/context_fixture.hpp"
#include "tests/ui/golden.hpp"
#include "ui/gl/framebuffer.hpp"
#include "ui/headless.hpp"
#include "ui/imgui_layer.hpp"
#include "ui/panels/panels.hpp"
#include "ui/scene/scene_source.hpp"
#include "ui/studio.hpp"
#include "ui/views/viewport.hpp"

namespace prism3d::ui::test {
namespace {
namespace fs = std::filesystem;

// Five views on an arc around the test scene (as studio_test.cpp), with short exposures.
std::vector<train::ImageTrajectory> arc_views() {
  std::vector<train::ImageTrajectory> out;
  for (int k = 0; k < 5; ++k) {
    train::ImageTrajectory tr;
    tr.name = "view_" + std::to_string(k) + ".png";
    const double a = -0.5 + 0.25 * k;
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T.topRightCorner<3, 1>() = Eigen::Vector3d(4.0 * std::sin(a), -0.3, 4.0 - 4.0 * std::cos(a));
    tr.init_pose = T;
    for (int i = 0; i < 7; ++i) {
      Eigen::Matrix4d Ti = T;
      Ti(0, 3) += 0.08 * (i / 6.0 - 0.5);
      tr.virtual_poses.push_back(Ti);
    }
    tr.last_loss = 0.01f * (k + 1);
    out.push_back(tr);
  }
  return out;
}

render::Camera intrinsics(int w, int h, double f) {
  render::Camera c;
  c.width = w;
  c.height = h;
  c.fx = c.fy = f;
  c.cx = 0.5 * w;
  c.cy = 0.5 * h;
  return c;
}

// Splats in a grid on each wall of a 6 x 6 x 2.5 room (z up): +x red, -x green, +y blue,
// -y yellow, floor grey, ceiling white; cameras on a ring of radius 0.9 at height 1.2 inside,
// each looking through the centre at the far wall.
struct Room {
  render::Gaussians g;
  std::vector<train::ImageTrajectory> views;
};

Room make_room(int n_views) {
  struct Wall {
    Eigen::Vector3d origin, du, dv;
    Eigen::Vector3f colour;
  };
  const std::vector<Wall> walls = {{{3, -3, 0}, {0, 6, 0}, {0, 0, 2.5}, {0.9f, 0.1f, 0.1f}},
                                   {{-3, -3, 0}, {0, 6, 0}, {0, 0, 2.5}, {0.1f, 0.9f, 0.1f}},
                                   {{-3, 3, 0}, {6, 0, 0}, {0, 0, 2.5}, {0.1f, 0.1f, 0.9f}},
                                   {{-3, -3, 0}, {6, 0, 0}, {0, 0, 2.5}, {0.9f, 0.9f, 0.1f}},
                                   {{-3, -3, 0}, {6, 0, 0}, {0, 6, 0}, {0.5f, 0.5f, 0.5f}},
                                   {{-3, -3, 2.5}, {6, 0, 0}, {0, 6, 0}, {0.95f, 0.95f, 0.95f}}};
  constexpr int kGrid = 24;
  Room r;
  r.g.resize(walls.size() * kGrid * kGrid);
  r.g.set_zero();
  size_t i = 0;
  for (const auto& w : walls)
    for (int a = 0; a < kGrid; ++a)
      for (int b = 0; b < kGrid; ++b, ++i) {
        const Eigen::Vector3d p = w.origin + (a + 0.5) / kGrid * w.du + (b + 0.5) / kGrid * w.dv;
        for (int k = 0; k < 3; ++k) r.g.means[3 * i + k] = float(p[k]);
        r.g.quats[4 * i] = 1;
        for (int k = 0; k < 3; ++k) r.g.log_scales[3 * i + k] = std::log(0.2f);
        r.g.opacity_logits[i] = 4;
        for (int c = 0; c < 3; ++c) r.g.sh0[3 * i + c] = (w.colour[c] - 0.5f) / 0.28209479f;
      }
  for (int k = 0; k < n_views; ++k) {
    const double a = 2 * M_PI * k / n_views;
    train::ImageTrajectory tr;
    tr.name = "view_" + std::to_string(k) + ".png";
    const Eigen::Vector3d eye(0.9 * std::cos(a), 0.9 * std::sin(a), 1.2);
    tr.init_pose = math::look_at_pose(eye, Eigen::Vector3d(-3 * std::cos(a), -3 * std::sin(a), 1.2), {0, 0, 1});
    tr.virtual_poses = {tr.init_pose, tr.init_pose};
    r.views.push_back(tr);
  }
  return r;
}

// Fraction of pixels whose colour is nearest to `c` among the room's wall colours.
double share_of(const io::Image& img, const Eigen::Vector3f& c) {
  const std::vector<Eigen::Vector3f> palette = {{0.9f, 0.1f, 0.1f}, {0.1f, 0.9f, 0.1f}, {0.1f, 0.1f, 0.9f},
                                                {0.9f, 0.9f, 0.1f}, {0.5f, 0.5f, 0.5f}, {0.95f, 0.95f, 0.95f},
                                                {0, 0, 0}};
  int hits = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Eigen::Vector3f p(img.pixel(x, y)[0], img.pixel(x, y)[1], img.pixel(x, y)[2]);
      float best = 1e9f;
      Eigen::Vector3f arg = palette[0];
      for (const auto& q : palette)
        if ((p - q).squaredNorm() < best) best = (p - q).squaredNorm(), arg = q;
      hits += (arg - c).squaredNorm() < 1e-6f;
    }
  return double(hits) / (img.width * img.height);
}

StudioState splats_only() {
  StudioState s;
  s.show_frusta = s.show_paths = s.show_points = false;
  return s;
}

class StudioOpenTest : public BackendTest {};

TEST_P(StudioOpenTest, ARunOpensLookingThroughItsFirstView) {
  auto source = make_static_source(make_scene(300, 7), 3, "arc", arc_views(), intrinsics(160, 120, 150));
  const auto snap = source->snapshot();
  Viewport opened;
  opened.render(*snap, splats_only(), 160, 120);
  const io::Image got = opened.read_image();
  StudioState through = splats_only();
  through.selected_image = 0;
  through.look_through = true;
  Viewport want_vp;
  want_vp.render(*snap, through, 160, 120);
  const io::Image want = want_vp.read_image();
  const ImageDiff d = compare(got, want);
  std::printf("opened view vs looking through view 0: mean %.5f max %.5f\n", d.mean_abs, d.max_abs);
  EXPECT_LT(d.mean_abs, 1.0 / 255);
  EXPECT_LT((opened.nav().eye() - snap->trajectories[0].init_pose.block<3, 1>(0, 3)).norm(), 1e-6);
  // Not trivially equal: the picture shows the scene, and another view differs.
  through.selected_image = 4;
  Viewport other;
  other.render(*snap, through, 160, 120);
  EXPECT_GT(compare(got, other.read_image()).mean_abs, 4 * d.mean_abs + 2.0 / 255);
}

TEST_P(StudioOpenTest, FrameSceneStandsInsideARoom) {
  for (int n : {6, 9}) {
    SCOPED_TRACE(std::to_string(n) + " views");
    const Room room = make_room(n);
    auto source = make_static_source(room.g, 0, "room", room.views, intrinsics(160, 120, 130));
    const auto snap = source->snapshot();
    Viewport vp;
    vp.render(*snap, splats_only(), 160, 120);
    // Opened through view 0 (at +x, looking through the centre): the far, green wall, with the
    // floor and ceiling above and below it.
    EXPECT_GT(share_of(vp.read_image(), {0.1f, 0.9f, 0.1f}), 0.4);
    vp.nav().orbit(300, 0);  // the user looks elsewhere, then asks to frame the scene
    vp.frame_scene(*snap);
    const Eigen::Vector3d eye = vp.nav().eye();
    EXPECT_LT(std::hypot(eye.x(), eye.y()), 0.9 * std::cos(M_PI / n)) << eye.transpose();  // inside the cameras
    EXPECT_NEAR(eye.z(), 1.2, 0.05);
    vp.render(*snap, splats_only(), 160, 120);
    const io::Image img = vp.read_image();
    // From the room's centre along view 0: the green wall fills the middle; floor and ceiling
    // the edges; never the outside of a wall or the black beyond.
    EXPECT_GT(share_of(img, {0.1f, 0.9f, 0.1f}), 0.5);
    EXPECT_LT(share_of(img, {0, 0, 0}), 0.02);
  }
}

// Writes a run folder the studio opens: point_cloud.ply, trajectories.tum, metrics.json. The
// folder is named after the test instance too: ctest runs each backend's instance as its own
// process, side by side, and a shared folder let one instance delete the other's metrics.json.
fs::path write_run(const std::string& name, const std::string& metrics) {
  std::string instance = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::replace(instance.begin(), instance.end(), '/', '_');
  const fs::path dir = fs::path(PRISM3D_BINARY_DIR) / (name + "_" + instance);
  fs::remove_all(dir);
  fs::create_directories(dir);
  io::write_gaussian_ply(dir / "point_cloud.ply", make_scene(300, 7));
  std::string tum;
  const auto views = arc_views();
  for (size_t k = 0; k < views.size(); ++k) {
    tum += "# " + std::to_string(k) + " " + views[k].name + "\n";
    for (size_t i = 0; i < views[k].virtual_poses.size(); ++i)
      tum += io::tum_line(double(k) + double(i) / 6.0, views[k].virtual_poses[i]);
  }
  std::ofstream(dir / "trajectories.tum") << tum;
  std::ofstream(dir / "metrics.json") << metrics;
  return dir;
}

TEST_P(StudioOpenTest, ImagesPanelShowsPerViewScoresWorstFirst) {
  // view_3 has no score: it goes last. PSNR order: 1 (21.5), 4 (24.0), 0 (26.25), 2 (30.1).
  const fs::path run = write_run("ui_test_run_scores", R"({"deblur_per_image": [
    {"name": "view_0.png", "psnr": 26.25, "ssim": 0.812},
    {"name": "view_1.png", "psnr": 21.5, "ssim": 0.701},
    {"name": "view_2.png", "psnr": 30.1, "ssim": 0.905},
    {"name": "view_4.png", "psnr": 24.0, "ssim": 0.765}]})");
  auto source = open_static_source(run);
  ASSERT_EQ(source->view_scores().size(), 4u);
  EXPECT_DOUBLE_EQ(source->view_scores().at("view_1.png").ssim, 0.701);
  ImGuiLayer layer;
  Studio studio(source);
  gl::Framebuffer target(gl::Framebuffer::Format::kRgba8);
  target.resize(1100, 600);
  for (int f = 0; f < 3; ++f) {
    ImGuiLayer::set_headless_input(1100, 600);
    layer.begin_frame();
    studio.frame();
    target.bind();
    layer.end_frame(1100, 600);
  }
  glFinish();
  EXPECT_EQ(studio.state().image_order, (std::vector<int>{1, 4, 0, 2, 3}));
  // The panel itself (right column), against a golden: the PSNR and SSIM columns, sorted.
  const io::Image all = image_from_rgba8(target.read_rgba8(), 1100, 600);
  io::Image panel;
  panel.width = 198;  // the right column: 0.18 x 1100
  panel.height = 150;
  for (int y = 0; y < panel.height; ++y)
    for (int x = 1100 - panel.width; x < 1100; ++x)
      for (int c = 0; c < 3; ++c) panel.data.push_back(all.pixel(x, y)[c]);
  expect_matches_golden(panel, "images_panel_scores.png");
}

TEST(ImagesPanel, OrderByEveryColumn) {
  train::Snapshot snap;
  snap.trajectories = arc_views();
  snap.trajectories[2].last_loss = 0.001f;
  const std::map<std::string, ViewScore> scores = {
      {"view_0.png", {26.0, 0.80}}, {"view_1.png", {21.0, 0.90}}, {"view_4.png", {24.0, 0.70}}};
  EXPECT_EQ(image_order(snap, scores, ImageSort::kPsnr, true), (std::vector<int>{1, 4, 0, 2, 3}));
  EXPECT_EQ(image_order(snap, scores, ImageSort::kPsnr, false), (std::vector<int>{0, 4, 1, 2, 3}));
  EXPECT_EQ(image_order(snap, scores, ImageSort::kSsim, true), (std::vector<int>{4, 0, 1, 2, 3}));
  EXPECT_EQ(image_order(snap, scores, ImageSort::kLoss, true), (std::vector<int>{2, 0, 1, 3, 4}));
  EXPECT_EQ(image_order(snap, scores, ImageSort::kIndex, false), (std::vector<int>{4, 3, 2, 1, 0}));
  EXPECT_EQ(image_order(snap, {}, ImageSort::kPsnr, true), (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(ImagesPanel, ABrokenMetricsFileLosesOnlyTheScores) {
  const fs::path run = write_run("ui_test_run_bad_scores", R"({"deblur_per_image": [{"name": "view_0.png"}]})");
  EXPECT_THROW(read_view_scores(run / "metrics.json"), Error);
  auto source = open_static_source(run);
  EXPECT_TRUE(source->view_scores().empty());
  EXPECT_EQ(source->snapshot()->trajectories.size(), 5u);
}

// Rows from the top, at column x, that keep the colour of the title bar (below the window's
// 1 px border): a title bar's height.
int title_height(const io::Image& img, int x) {
  const float* top = img.pixel(x, 2);
  int y = 2;
  while (y < img.height && std::abs(img.pixel(x, y)[0] - top[0]) + std::abs(img.pixel(x, y)[2] - top[2]) < 0.02f) ++y;
  return y;
}

TEST_P(StudioOpenTest, ContentScaleScalesTextAndPanels) {
  auto source = make_static_source(make_scene(300, 7), 3, "seeded", arc_views(), intrinsics(160, 120, 150));
  const io::Image one = render_studio_image(source, 1280, 800, 3, -1, 0.5f, 1.0f);
  const io::Image two = render_studio_image(source, 2560, 1600, 3, -1, 0.5f, 2.0f);
  const int h1 = title_height(one, 150), h2 = title_height(two, 300);
  std::printf("title bar: %d px at scale 1, %d px at scale 2\n", h1, h2);
  EXPECT_GE(h1, 12);
  EXPECT_NEAR(h2, 2 * h1, 4);
  // The same layout at twice the pixels: halved, the scale-2 picture is the scale-1 one (up to
  // the fonts' rasterisation); drawn at scale 1 instead, everything would be half as big.
  auto halve = [](const io::Image& img) {
    io::Image h;
    h.width = img.width / 2;
    h.height = img.height / 2;
    for (int y = 0; y < h.height; ++y)
      for (int x = 0; x < h.width; ++x)
        for (int c = 0; c < 3; ++c)
          h.data.push_back(0.25f * (img.pixel(2 * x, 2 * y)[c] + img.pixel(2 * x + 1, 2 * y)[c] +
                                    img.pixel(2 * x, 2 * y + 1)[c] + img.pixel(2 * x + 1, 2 * y + 1)[c]));
    return h;
  };
  const double scaled = compare(halve(two), one).mean_abs;
  const double unscaled = compare(halve(render_studio_image(source, 2560, 1600, 3, -1, 0.5f, 1.0f)), one).mean_abs;
  std::printf("halved 2560x1600 vs 1280x800: %.4f at scale 2, %.4f at scale 1\n", scaled, unscaled);
  EXPECT_LT(scaled, 0.5 * unscaled);
}

INSTANTIATE_TEST_SUITE_P(Backends, StudioOpenTest, ::testing::Values(app::Backend::kEgl, app::Backend::kOsmesa),
                         backend_name);

}  // namespace
}  // namespace prism3d::ui::test
