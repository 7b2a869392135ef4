// End-to-end tests of the builtin dense-flow SfM on synthetic room sequences (sharp, blurred,
// shuffled/unordered): registration, Sim(3)-aligned camera-centre error, reprojection error,
// and a model that reads back.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "core/common/error.hpp"
#include "core/eval/pose_error.hpp"
#include "core/io/colmap_model.hpp"
#include "core/math/so3.hpp"
#include "core/sfm/geometry.hpp"
#include "core/sfm/initialize.hpp"
#include "synthetic_room.hpp"

namespace prism3d::sfm {
namespace {

constexpr int kW = 160, kH = 120, kViews = 8;
constexpr double kFocal = 170;

struct Sequence {
  std::vector<io::Image> images;
  std::vector<std::string> names;
  std::vector<test::PinholeView> views;
};

Sequence make_sequence(bool blurred) {
  Sequence s;
  test::SyntheticRoom room;
  s.views = test::sweep_views(kViews);
  for (int k = 0; k < kViews; ++k) {
    const auto exposure =
        blurred ? test::blurred_exposure(s.views[k], 0.25, 7) : std::vector<test::PinholeView>{s.views[k]};
    s.images.push_back(room.render(exposure, kW, kH, kFocal, blurred ? 2 : 3));
    s.names.push_back("img_" + std::to_string(k) + ".png");
  }
  return s;
}

const Sequence& sharp() {
  static const Sequence s = make_sequence(false);
  return s;
}
const Sequence& blurred() {
  static const Sequence s = make_sequence(true);
  return s;
}

Eigen::Matrix4d c2w(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R.transpose();
  T.topRightCorner<3, 1>() = -R.transpose() * t;
  return T;
}

// Relative APE (RMSE / radius of the GT centres) of the registered images.
eval::ApeResult ape_of(const io::ColmapModel& model, const std::vector<std::string>& names,
                       const std::vector<test::PinholeView>& views) {
  std::vector<Eigen::Matrix4d> est, gt;
  for (const auto& [id, img] : model.images) {
    const auto it = std::find(names.begin(), names.end(), img.name);
    if (it == names.end()) continue;
    const auto& v = views[it - names.begin()];
    est.push_back(c2w(math::quaternion_to_rotation<double>(img.qvec), img.tvec));
    gt.push_back(c2w(v.R, v.t));
  }
  return eval::compute_ape(est, gt, eval::AlignMode::kSim3);
}

// Largest angle between estimated and true relative rotations R_i R_ref^T: free of the world
// frame, unlike rotations after a Sim(3) fit of nearly collinear centres.
double max_relative_rotation_deg(const io::ColmapModel& model, const std::vector<std::string>& names,
                                 const std::vector<test::PinholeView>& views) {
  const auto& ref = model.images.begin()->second;
  const auto ref_it = std::find(names.begin(), names.end(), ref.name);
  const Eigen::Matrix3d Re0 = math::quaternion_to_rotation<double>(ref.qvec), Rg0 = views[ref_it - names.begin()].R;
  double worst = 0;
  for (const auto& [id, img] : model.images) {
    const auto it = std::find(names.begin(), names.end(), img.name);
    const Eigen::Matrix3d Re = math::quaternion_to_rotation<double>(img.qvec) * Re0.transpose();
    const Eigen::Matrix3d Rg = views[it - names.begin()].R * Rg0.transpose();
    worst = std::max(worst, eval::rotation_error_deg(Re, Rg));
  }
  return worst;
}

InitOptions quiet_options() {
  InitOptions o;
  o.quiet = std::getenv("PRISM3D_SFM_VERBOSE") == nullptr;
  o.flow.grid_spacing = 8;
  return o;
}

TEST(BuiltinSfm, SharpSequenceRegistersAllWithSmallPoseError) {
  const auto& s = sharp();
  const InitResult r = initialize_builtin(s.images, s.names, quiet_options());
  EXPECT_EQ(r.stats.registered_images, kViews);
  EXPECT_GT(r.stats.points, 200u);
  EXPECT_LT(r.stats.mean_reprojection_error_px, 1.0);
  const auto ape = ape_of(r.model, s.names, s.views);
  EXPECT_LT(ape.relative_rmse, 0.02) << "rmse " << ape.translation.rmse << " radius " << ape.gt_radius;
  EXPECT_LT(max_relative_rotation_deg(r.model, s.names, s.views), 0.5);
  EXPECT_NEAR(r.stats.focal_px, kFocal, 0.05 * kFocal);
  EXPECT_EQ(r.stats.working_side_px, kW);  // everything registered: no smaller resolution tried
  EXPECT_EQ(r.stats.presmooth_px, 1.0);    // sharp: no heavy-blur pass
  // Point colours come from the images: the room is never black.
  int dark = 0;
  for (const auto& [id, p] : r.model.points) dark += p.rgb[0] + p.rgb[1] + p.rgb[2] < 10;
  EXPECT_LT(dark, static_cast<int>(r.model.points.size()) / 20);
  // COLMAP pixel convention: every observation lies inside the image.
  for (const auto& [id, img] : r.model.images)
    for (const auto& xy : img.xys) {
      EXPECT_GE(xy.x(), 0);
      EXPECT_LE(xy.x(), kW);
      EXPECT_GE(xy.y(), 0);
      EXPECT_LE(xy.y(), kH);
    }
  const auto dir = std::filesystem::temp_directory_path() / "prism3d_sfm_builtin_model";
  std::filesystem::remove_all(dir);
  io::write_colmap_model_binary(r.model, dir);
  const io::ColmapModel back = io::read_colmap_model(dir);
  EXPECT_EQ(back.images.size(), r.model.images.size());
  EXPECT_EQ(back.points.size(), r.model.points.size());
  EXPECT_EQ(back.cameras.at(1).model, math::CameraModel::kPinhole);
  std::filesystem::remove_all(dir);
}

TEST(BuiltinSfm, MotionBlurredSequenceStillRegisters) {
  const auto& s = blurred();
  const InitResult r = initialize_builtin(s.images, s.names, quiet_options());
  EXPECT_EQ(r.stats.registered_images, kViews);
  EXPECT_LT(r.stats.mean_reprojection_error_px, 1.0);
  const auto ape = ape_of(r.model, s.names, s.views);
  EXPECT_LT(ape.relative_rmse, 0.05) << "rmse " << ape.translation.rmse << " radius " << ape.gt_radius;
}

// Under a heavy shake that turns from view to view the first model explains its tracks only to
// ~0.75 px, which marks heavy blur: the whole reconstruction is redone, by default on flow between
// pairs blurred along each other's estimated blur paths, or on images low-passed by sigma 3, and
// kept, as it registers every view. (Whether the pass is the more accurate is the benchmark's
// question, docs/benchmarks.md#initialisation: on this small room it is within noise of
// the first.)
TEST(BuiltinSfm, HeavyBlurIsSeenInTheFirstModelAndRedoneWithBlurPathsOrAStrongerLowPass) {
  test::SyntheticRoom room;
  const auto views = test::sweep_views(kViews);
  std::vector<io::Image> images;
  std::vector<std::string> names;
  for (int k = 0; k < kViews; ++k) {
    images.push_back(room.render(test::shaken_exposure(views[k], k, 0.3, 9), kW, kH, kFocal, 2));
    names.push_back("img_" + std::to_string(k) + ".png");
  }
  InitOptions o = quiet_options();
  o.heavy_blur.presmooth_px = 0;  // off: the first model as it is
  const InitResult first = initialize_builtin(images, names, o);
  ASSERT_EQ(first.stats.registered_images, kViews);
  EXPECT_EQ(first.stats.presmooth_px, 1.0);
  EXPECT_GT(first.stats.mean_reprojection_error_px, o.heavy_blur.error_px);
  EXPECT_FALSE(first.stats.blur_paths);
  const InitResult r = initialize_builtin(images, names, quiet_options());
  EXPECT_EQ(r.stats.registered_images, kViews);
  EXPECT_EQ(r.stats.presmooth_px, 1.0);
  EXPECT_TRUE(r.stats.blur_paths);
  EXPECT_GT(r.stats.seconds, first.stats.seconds);  // both passes are counted
  EXPECT_LT(ape_of(r.model, names, views).relative_rmse, 0.25);
  InitOptions sigma = quiet_options();
  sigma.heavy_blur.pass = HeavyPass::kPresmooth;
  const InitResult s3 = initialize_builtin(images, names, sigma);
  EXPECT_EQ(s3.stats.registered_images, kViews);
  EXPECT_EQ(s3.stats.presmooth_px, 3.0);
  EXPECT_FALSE(s3.stats.blur_paths);
  EXPECT_LT(ape_of(s3.model, names, views).relative_rmse, 0.25);
}

// Same input, same thread count, same model: bit for bit (two threads for the flow and the
// matcher; the bundle adjustment is single-threaded because two Ceres threads sum the cost in a
// scheduling-dependent order).
TEST(BuiltinSfm, TwoThreadsGiveTheSameModelEveryRun) {
  const auto& s = blurred();
  InitOptions o = quiet_options();
  o.threads = 2;
  const InitResult a = initialize_builtin(s.images, s.names, o);
  const InitResult b = initialize_builtin(s.images, s.names, o);
  ASSERT_EQ(a.model.images.size(), b.model.images.size());
  ASSERT_EQ(a.model.points.size(), b.model.points.size());
  for (const auto& [id, img] : a.model.images) {
    const auto& other = b.model.images.at(id);
    EXPECT_EQ(img.qvec, other.qvec) << img.name;
    EXPECT_EQ(img.tvec, other.tvec) << img.name;
  }
  EXPECT_EQ(a.stats.focal_px, b.stats.focal_px);
}

TEST(BuiltinSfm, UnorderedShuffledImagesWithSimpleRadial) {
  const auto& s = sharp();
  std::vector<int> order(kViews);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(7));
  std::vector<io::Image> images;
  std::vector<std::string> names;
  for (int i : order) {
    images.push_back(s.images[i]);
    names.push_back(s.names[i]);
  }
  InitOptions o = quiet_options();
  o.view_graph.mode = ViewGraphMode::kUnordered;
  o.reconstruction.camera_model = math::CameraModel::kSimpleRadial;
  const InitResult r = initialize_builtin(images, names, o);
  EXPECT_EQ(r.stats.registered_images, kViews);
  EXPECT_LT(r.stats.mean_reprojection_error_px, 1.0);
  EXPECT_EQ(r.model.cameras.at(1).model, math::CameraModel::kSimpleRadial);
  // k1 is weakly observable from a sideways sweep (the structure absorbs part of it): only bounded.
  EXPECT_LT(std::abs(r.model.cameras.at(1).params[3]), 0.2);
  // ... and so is the focal length together with k1 (PINHOLE tests hold it to 5 %).
  EXPECT_NEAR(r.stats.focal_px, kFocal, 0.10 * kFocal);
  const auto ape = ape_of(r.model, s.names, s.views);
  EXPECT_LT(ape.relative_rmse, 0.03) << "rmse " << ape.translation.rmse << " radius " << ape.gt_radius;
}

// A view that no resolution can register (noise) makes the SfM try smaller working
// resolutions; none registers more, so the full-resolution model stays, with its accuracy.
TEST(BuiltinSfm, AnUnregistrableViewKeepsTheFullResolutionModel) {
  const auto& s = sharp();
  std::vector<io::Image> images = s.images;
  std::vector<std::string> names = s.names;
  io::Image noise = s.images[0];
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (float& v : noise.data) v = u(rng);
  images.push_back(noise);
  names.push_back("noise.png");
  const InitResult r = initialize_builtin(images, names, quiet_options());
  EXPECT_EQ(r.stats.registered_images, kViews);
  EXPECT_EQ(r.stats.working_side_px, kW);
  // The sigma-3 pass ran too (a view is missing) but registered no more views: not kept.
  EXPECT_EQ(r.stats.presmooth_px, 1.0);
  for (const auto& [id, img] : r.model.images) EXPECT_NE(img.name, "noise.png");
  EXPECT_LT(ape_of(r.model, s.names, s.views).relative_rmse, 0.02);
}

// Sharp images: tracks from full-resolution flow explain the model better than the default
// half-resolution flow's, so the refit is kept, and it must bring the poses closer to the truth.
TEST(BuiltinSfm, FullResolutionRefitIsKeptOnSharpImagesAndImprovesPoses) {
  const auto& s = sharp();
  InitOptions o = quiet_options();
  o.features.enabled = false;  // the refit's own effect
  o.refit.fine_flow = false;
  const InitResult coarse = initialize_builtin(s.images, s.names, o);
  o.refit.fine_flow = true;
  const InitResult fine = initialize_builtin(s.images, s.names, o);
  EXPECT_FALSE(coarse.stats.fine_refit);
  ASSERT_TRUE(fine.stats.fine_refit);
  EXPECT_EQ(fine.stats.registered_images, kViews);
  EXPECT_LT(fine.stats.mean_reprojection_error_px, coarse.stats.mean_reprojection_error_px);
  const double ape_coarse = ape_of(coarse.model, s.names, s.views).relative_rmse;
  const double ape_fine = ape_of(fine.model, s.names, s.views).relative_rmse;
  std::printf("relative APE: half-resolution flow %.4f %%, refit %.4f %%\n", 100 * ape_coarse, 100 * ape_fine);
  EXPECT_LT(ape_fine, 0.8 * ape_coarse);
  EXPECT_LT(max_relative_rotation_deg(fine.model, s.names, s.views),
            max_relative_rotation_deg(coarse.model, s.names, s.views));
}

// Median reprojection residual (px) of the tracks triangulated at the true poses.
double residual_at_truth(const BuiltinTracks& bt, const std::vector<test::PinholeView>& views) {
  SfmState state;
  state.camera = {kFocal / bt.sx, bt.width / 2.0, bt.height / 2.0, 0, bt.width, bt.height};
  for (const auto& v : views) state.poses.push_back({math::so3_log<double>(v.R), v.t, true});
  std::vector<double> r;
  for (SfmTrack t : bt.tracks)
    if (t.obs.size() >= 3 && triangulate_track(state, t, {0.0, 1e9}))
      for (const auto& o : t.obs) r.push_back(reprojection_error(state, t, o));
  if (r.empty()) return 1e9;
  std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
  return r[r.size() / 2];
}

// Why the fine refit exists: DIS run to full resolution follows the true projections of sharp
// images more closely than the default half-resolution flow.
TEST(BuiltinSfm, FullResolutionFlowTracksAreCloserToTheTruth) {
  const auto& s = sharp();
  const BuiltinTracks half = builtin_tracks(s.images, quiet_options(), false);
  const BuiltinTracks full = builtin_tracks(s.images, quiet_options(), true);
  ASSERT_GT(half.tracks.size(), 100u);
  ASSERT_GT(full.tracks.size(), 100u);
  EXPECT_EQ(full.width, kW);
  const double rh = residual_at_truth(half, s.views), rf = residual_at_truth(full, s.views);
  std::printf("median residual at the true poses: half-resolution flow %.3f px, full %.3f px\n", rh, rf);
  EXPECT_LT(rh, 0.5);
  EXPECT_LT(rf, 0.85 * rh);
}

// The SIFT tracks land on the true projections (this room's flow, rendered without blur, is
// more precise still: 0.02 px), and their errors are independent of the flow's, so the model
// they refine is closer to the true poses.
TEST(BuiltinSfm, FeatureTracksAreOnTheTruthAndImprovePoses) {
  const auto& s = sharp();
  const BuiltinTracks sift = builtin_feature_tracks(s.images, quiet_options());
  ASSERT_GT(sift.tracks.size(), 100u);
  for (const auto& t : sift.tracks)
    for (const auto& o : t.obs) {
      ASSERT_GT(o.weight, 0.0f);
      ASSERT_LE(o.weight, quiet_options().features.weight);
    }
  const double rs = residual_at_truth(sift, s.views);
  std::printf("median residual of the SIFT tracks at the true poses: %.3f px\n", rs);
  EXPECT_LT(rs, 0.1);

  InitOptions o = quiet_options();
  o.features.enabled = false;
  const InitResult flow_only = initialize_builtin(s.images, s.names, o);
  o.features.enabled = true;
  const InitResult with_features = initialize_builtin(s.images, s.names, o);
  EXPECT_EQ(flow_only.stats.feature_tracks, 0);
  EXPECT_GT(with_features.stats.feature_tracks, 100);
  ASSERT_EQ(with_features.stats.registered_images, kViews);
  const double a0 = ape_of(flow_only.model, s.names, s.views).relative_rmse;
  const double a1 = ape_of(with_features.model, s.names, s.views).relative_rmse;
  std::printf("relative APE: flow tracks %.4f %%, with SIFT tracks %.4f %%\n", 100 * a0, 100 * a1);
  EXPECT_LT(a1, 0.85 * a0);
}

TEST(BuiltinSfm, RejectsTooFewOrUnrelatedImages) {
  const auto& s = sharp();
  EXPECT_THROW(initialize_builtin({s.images[0]}, {"a.png"}, quiet_options()), Error);
  io::Image flat = s.images[0];
  std::fill(flat.data.begin(), flat.data.end(), 0.5f);
  EXPECT_THROW(initialize_builtin({flat, flat, flat}, {"a.png", "b.png", "c.png"}, quiet_options()), Error);
}

}  // namespace
}  // namespace prism3d::sfm
