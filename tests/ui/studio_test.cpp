// Headless pictures on EGL and OSMesa against golden PNGs; GL splats against the CPU rasterizer;
// the studio layout; static scene edits and run-folder parsing.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>

#include "core/common/error.hpp"
#include "tests/ui/context_fixture.hpp"
#include "tests/ui/golden.hpp"
#include "ui/headless.hpp"
#include "ui/scene/scene_source.hpp"
#include "ui/studio.hpp"
#include "ui/studio_export.hpp"
#include "ui/views/viewport.hpp"
#include "ui/scene/box_select.hpp"
#include "core/render/gaussian_rows.hpp"
#include "ui/scene/exposure_pose.hpp"
#include "ui/render/projection.hpp"
#include "core/io/atomic_file.hpp"
#include "core/render/rasterizer_factory.hpp"

namespace prism3d::ui::test {
namespace {

// Five training views on an arc looking at the scene, each with a short sideways exposure.
std::vector<train::ImageTrajectory> make_trajectories() {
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
      Ti(1, 3) += 0.02 * std::sin(i);
      tr.virtual_poses.push_back(Ti);
    }
    tr.knots = {tr.virtual_poses.front(), tr.virtual_poses[3], tr.virtual_poses.back()};
    tr.last_loss = 0.01f * (k + 1);
    out.push_back(tr);
  }
  return out;
}

render::Camera train_intrinsics() {
  render::Camera c;
  c.width = 160;
  c.height = 120;
  c.fx = c.fy = 150;
  c.cx = 80;
  c.cy = 60;
  return c;
}

class StudioTest : public BackendTest {};

TEST_P(StudioTest, SplatsMatchGolden) {
  SplatStyle style;
  style.background = Eigen::Vector3f(0.1f, 0.2f, 0.3f);
  const io::Image img = render_gaussians(make_scene(300, 7), make_camera(96, 72), style);
  // A picture that is all background would pass trivially: most pixels must be covered.
  int covered = 0;
  for (int i = 0; i < img.width * img.height; ++i)
    covered += std::abs(img.data[3 * i] - 0.1f) + std::abs(img.data[3 * i + 2] - 0.3f) > 0.05f;
  EXPECT_GT(covered, img.width * img.height / 2);
  expect_matches_golden(img, "splats_96x72.png");
}

TEST_P(StudioTest, DepthModeMatchesGolden) {
  SplatStyle style;
  style.mode = RenderMode::kDepth;
  expect_matches_golden(render_gaussians(make_scene(300, 7), make_camera(96, 72), style), "depth_96x72.png");
}

TEST_P(StudioTest, SplatsMatchCpuRasterizer) {
  const auto g = make_scene(400, 21);
  const auto cam = make_camera(128, 96);
  SplatStyle style;
  style.background = Eigen::Vector3f(0.0f, 0.0f, 0.0f);
  const io::Image gl_img = render_gaussians(g, cam, style, true);
  render::RenderOptions opt;
  opt.sh_degree = 3;
  const auto cpu = render::make_rasterizer(render::Backend::kCpu, 1);
  const render::Render r = cpu->forward(g, cam, opt);
  io::Image ref;
  ref.width = r.width;
  ref.height = r.height;
  ref.data = r.color;
  const ImageDiff d = compare(gl_img, ref);
  std::printf("GL vs the CPU rasterizer: mean %.5f p99 %.5f max %.5f\n", d.mean_abs, d.p99, d.max_abs);
  EXPECT_LT(d.mean_abs, 1.0 / 255);
  EXPECT_LT(d.p99, 4.0 / 255);
}

TEST_P(StudioTest, StudioLayoutMatchesGolden) {
  auto source = make_static_source(make_scene(300, 7), 3, "seeded test scene", make_trajectories(), train_intrinsics());
  const io::Image img = render_studio_image(source, 800, 500, 3, 2, 0.5f);
  // The viewport (centre) shows splats and overlays, not only the panel background.
  double var = 0, mean = 0;
  const int x0 = 300, x1 = 600, y0 = 50, y1 = 300;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) mean += img.pixel(x, y)[1];
  mean /= (x1 - x0) * (y1 - y0);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) var += std::pow(img.pixel(x, y)[1] - mean, 2);
  EXPECT_GT(var / ((x1 - x0) * (y1 - y0)), 1e-3);
  expect_matches_golden(img, "studio_800x500.png");
}

TEST_P(StudioTest, LookThroughImageShowsTheScene) {
  auto source = make_static_source(make_scene(300, 7), 3, "seeded", make_trajectories(), train_intrinsics());
  const io::Image img = render_viewport_image(*source, 160, 120, 2, 0.5f);
  expect_matches_golden(img, "look_through_160x120.png");
}

// A screenshot is the full widget size and the same picture whatever the adaptive resolution.
TEST_P(StudioTest, ViewportCaptureIsFullSizeUnderAdaptiveResolution) {
  auto source = make_static_source(make_scene(300, 7), 3, "seeded", make_trajectories(), train_intrinsics());
  const auto snap = source->snapshot();
  StudioState state;
  state.selected_image = 2;
  state.look_through = true;
  Viewport full;
  full.render(*snap, state, 160, 120);
  const io::Image want = full.read_image();
  Viewport adaptive;
  adaptive.set_adaptive(1e-6);  // every frame is over budget: the resolution drops at once
  for (int k = 0; k < 3; ++k) adaptive.render(*snap, state, 160, 120);
  ASSERT_LT(adaptive.render_scale(), 1.0);
  EXPECT_LT(adaptive.width(), 160);
  const double scale = adaptive.render_scale();
  const io::Image got = adaptive.capture_full(*snap, state);
  ASSERT_EQ(got.width, 160);
  ASSERT_EQ(got.height, 120);
  EXPECT_EQ(got.data, want.data);
  EXPECT_EQ(adaptive.render_scale(), scale);  // the adaptive state is kept
}

INSTANTIATE_TEST_SUITE_P(Backends, StudioTest, ::testing::Values(app::Backend::kEgl, app::Backend::kOsmesa),
                         backend_name);

TEST(StaticSource, DeleteBumpsGaussiansVersionAndCropKeepsInside) {
  auto source = make_static_source(make_scene(100, 5), 3, "s");
  const auto before = source->snapshot();
  // A static scene numbers its Gaussians 0..N-1; ids it does not hold are ignored.
  source->delete_gaussians({0, 5, 99, 1000, std::uint64_t(1) << 40});
  const auto after = source->snapshot();
  EXPECT_EQ(after->gaussians->size(), 97u);
  EXPECT_GT(after->gaussians_version, before->gaussians_version);
  EXPECT_EQ(before->gaussians->size(), 100u);  // published snapshots never change
  EXPECT_EQ(after->gaussians->means[0], before->gaussians->means[3]);
  EXPECT_EQ(after->undo_depth, 1);
  source->delete_gaussians({0});  // id 0 is gone already (ids are never reused): nothing to undo
  EXPECT_EQ(source->snapshot()->undo_depth, 1);
  source->delete_gaussians({1});
  source->undo_delete();
  EXPECT_EQ(source->snapshot()->gaussians->size(), 97u);
  source->undo_delete();
  const auto undone = source->snapshot();
  EXPECT_EQ(undone->gaussians->size(), 100u);
  EXPECT_EQ(undone->undo_depth, 0);
  EXPECT_GT(undone->gaussians_version, after->gaussians_version);  // the viewport re-uploads
  EXPECT_EQ(undone->gaussians->means, before->gaussians->means);
  source->undo_delete();  // nothing left: no change
  EXPECT_EQ(source->snapshot()->version, undone->version);
  source->delete_gaussians({0, 5, 99});

  CropBox box;
  box.enabled = true;
  box.min = Eigen::Vector3f(-0.5f, -10, -10);
  box.max = Eigen::Vector3f(0.5f, 10, 10);
  const render::Gaussians kept = apply_crop(*after->gaussians, box);
  ASSERT_GT(kept.size(), 10u);
  ASSERT_LT(kept.size(), 90u);
  for (size_t i = 0; i < kept.size(); ++i) EXPECT_LE(std::abs(kept.means[3 * i]), 0.5f);
  box.enabled = false;
  EXPECT_EQ(apply_crop(*after->gaussians, box).size(), 97u);
}

TEST(StaticSource, TumTrajectoriesGroupPerImageAndReportBadLines) {
  const auto dir = std::filesystem::path(PRISM3D_BINARY_DIR) / "ui_test_tum";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "good.tum");
    f << "# t tx ty tz qx qy qz qw\n0 0 0 0 0 0 0 1\n0.5 1 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n0 2 0 0 0 0 0 1\n";
  }
  const auto t = read_tum_trajectories(dir / "good.tum");
  ASSERT_EQ(t.size(), 2u);  // images 0 and 1
  EXPECT_EQ(t[0].virtual_poses.size(), 3u);
  EXPECT_DOUBLE_EQ(t[0].virtual_poses[2](0, 3), 1.0);  // sorted by u (stable): x=0, x=2, then u=0.5
  {
    std::ofstream f(dir / "bad.tum");
    f << "0 0 0 0 0 0 0 1\n0.5 1 0 zero 0 0 0 1\n";
  }
  try {
    read_tum_trajectories(dir / "bad.tum");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tum:2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace prism3d::ui::test

namespace prism3d::ui::test {
namespace {

TEST(BoxSelect, PicksTheGaussiansWhoseCentresProjectIntoTheBox) {
  render::Gaussians g = make_scene(300, 11);
  const render::Camera cam = make_camera(160, 120);
  // One Gaussian behind the camera, exactly on the optical axis: it projects nowhere.
  const Eigen::Vector3d behind = cam.R.transpose() * (Eigen::Vector3d(0, 0, -2) - cam.t);
  for (int k = 0; k < 3; ++k) g.means[3 * 7 + k] = float(behind[k]);
  const PixelRect left{80.0f, 0.0f, 0.0f, 120.0f};  // corners in any order
  const auto sel = select_in_rect(g, cam, left, {}, {}, false);
  ASSERT_EQ(sel.size(), g.size());
  size_t n = 0;
  for (size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d p = cam.R * Eigen::Vector3d(g.means[3 * i], g.means[3 * i + 1], g.means[3 * i + 2]) + cam.t;
    const double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
    const bool want = p.z() > 0.01 && u >= 0 && u <= 80 && v >= 0 && v <= 120;
    EXPECT_EQ(bool(sel[i]), want) << i;
    n += sel[i];
  }
  EXPECT_EQ(sel[7], 0);
  EXPECT_GT(n, 50u);
  EXPECT_LT(n, 250u);

  // Not selectable (outside the crop box) stays unselected; add keeps the previous selection.
  std::vector<std::uint8_t> selectable(g.size(), 1), before(g.size(), 0);
  selectable[0] = selectable[1] = 0;
  before[2] = 1;
  const auto all = select_in_rect(g, cam, PixelRect{-1e6f, -1e6f, 1e6f, 1e6f}, selectable, before, true);
  EXPECT_EQ(all[0], 0);
  EXPECT_EQ(all[1], 0);
  EXPECT_EQ(all[2], 1);
  const PixelRect empty{500, 500, 600, 600};
  EXPECT_EQ(select_in_rect(g, cam, empty, {}, before, true), before);
  EXPECT_EQ(select_in_rect(g, cam, empty, {}, before, false), std::vector<std::uint8_t>(g.size(), 0));
}

// A selection made on one snapshot, shown on a later one in which training removed and moved
// rows: the same Gaussians (by id) stay selected, the removed ones drop out.
TEST(BoxSelect, CarriedSelectionFollowsTheGaussiansNotTheRows) {
  render::Gaussians g = make_scene(20, 3);
  render::assign_gaussian_ids(g);
  std::vector<std::uint8_t> sel(g.size(), 0);
  sel[2] = sel[5] = sel[19] = 1;
  EXPECT_EQ(carry_selection(sel, &g, g), sel);
  render::Gaussians later = g;
  std::vector<std::uint8_t> gone(g.size(), 0);
  gone[0] = gone[5] = 1;
  render::remove_gaussian_rows(later, gone);   // rows after 0 move up by one (or two)
  const std::size_t src[] = {3}, dst[] = {1};  // row 1 (was 2) becomes a copy of row 3
  render::copy_gaussian_rows(later, src, dst);
  const auto carried = carry_selection(sel, &g, later);
  ASSERT_EQ(carried.size(), later.size());
  std::vector<std::uint8_t> want(later.size(), 0);
  want[17] = 1;  // id 19; id 2's row now holds a new Gaussian, id 5 is gone
  EXPECT_EQ(carried, want);
  EXPECT_TRUE(carry_selection(sel, nullptr, later).empty());
}

TEST(StudioExport, DeblurredImagesAreMidExposureRendersAndTumRoundTrips) {
  const auto dir = std::filesystem::path(PRISM3D_BINARY_DIR) / "ui_test_export";
  std::filesystem::remove_all(dir);
  train::Snapshot snap;
  snap.gaussians = std::make_shared<render::Gaussians>(make_scene(200, 4, 1));
  snap.sh_degree = 1;
  snap.intrinsics = train_intrinsics();
  snap.trajectories = make_trajectories();
  snap.iteration = 123;

  CropBox no_crop;
  ASSERT_EQ(export_deblurred(snap, no_crop, dir / "deblurred"), 5);
  for (int k : {0, 4}) {
    const auto& tr = snap.trajectories[k];
    const io::Image got = io::read_image(dir / "deblurred" / tr.name);
    const io::Image want = render_sharp_view(*snap.gaussians, 1, camera_from_pose(pose_at(tr, 0.5), snap.intrinsics));
    ASSERT_EQ(got.width, 160);
    ASSERT_EQ(got.height, 120);
    double max_err = 0;
    for (size_t i = 0; i < got.data.size(); ++i)
      max_err = std::max(max_err, std::abs(double(got.data[i]) - std::clamp(double(want.data[i]), 0.0, 1.0)));
    EXPECT_LE(max_err, 0.5 / 255 + 1e-6) << tr.name;  // 8-bit rounding only
  }
  // The crop box applies: cropping everything away leaves the background.
  CropBox none;
  none.enabled = true;
  none.min = none.max = Eigen::Vector3f::Constant(100);
  ASSERT_EQ(export_deblurred(snap, none, dir / "cropped"), 5);
  const io::Image bg = io::read_image(dir / "cropped" / "view_2.png");
  EXPECT_EQ(*std::max_element(bg.data.begin(), bg.data.end()), 0.0f);

  io::write_file_atomic(dir / "t.tum", trajectories_tum(snap));
  const auto back = read_tum_trajectories(dir / "t.tum");
  ASSERT_EQ(back.size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(back[k].name, snap.trajectories[k].name);
    ASSERT_EQ(back[k].virtual_poses.size(), 7u);
    for (size_t j = 0; j < 7; ++j)
      EXPECT_LT((back[k].virtual_poses[j] - snap.trajectories[k].virtual_poses[j]).cwiseAbs().maxCoeff(), 1e-6);
  }

  train::Snapshot empty;
  EXPECT_THROW(export_deblurred(empty, no_crop, dir / "x"), Error);
}

}  // namespace
}  // namespace prism3d::ui::test
