// Bundle adjustment and geometry helpers on synthetic points and cameras with known answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/math/so3.hpp"
#include "core/sfm/bundle_adjustment.hpp"
#include "core/sfm/geometry.hpp"
#include "core/sfm/incremental.hpp"

namespace prism3d::sfm {
namespace {

SfmState make_truth(std::mt19937& rng, int cameras, int points) {
  std::uniform_real_distribution<double> U(-1, 1);
  SfmState s;
  s.camera = SfmCamera{300, 160, 120, 0, 320, 240};
  for (int c = 0; c < cameras; ++c) {
    SfmPose p;
    p.rotation = Eigen::Vector3d(0.05 * U(rng), 0.2 * (c - cameras / 2.0) / cameras, 0.03 * U(rng));
    const Eigen::Vector3d centre(0.8 * (c - cameras / 2.0) / cameras * 2, 0.1 * U(rng), 0.1 * U(rng));
    p.translation = -math::so3_exp<double>(p.rotation) * centre;
    p.registered = true;
    s.poses.push_back(p);
  }
  for (int i = 0; i < points; ++i) {
    SfmTrack t;
    t.xyz = Eigen::Vector3d(2 * U(rng), 1.5 * U(rng), 5 + U(rng));
    t.has_point = true;
    for (int c = 0; c < cameras; ++c) {
      const auto px = project(s.camera, s.poses[c], t.xyz);
      if (!px) continue;
      SfmObservation o;
      o.image = c;
      o.xy = *px;
      t.obs.push_back(o);
    }
    s.tracks.push_back(t);
  }
  s.gauge_image = 0;
  s.scale_image = cameras - 1;
  return s;
}

TEST(BundleAdjustment, RecoversPosesPointsAndFocalFromNoisyStart) {
  std::mt19937 rng(3);
  const SfmState truth = make_truth(rng, 6, 300);
  SfmState noisy = truth;
  std::normal_distribution<double> N(0, 1);
  for (auto& t : noisy.tracks) {
    for (auto& o : t.obs) o.xy += 0.3 * Eigen::Vector2d(N(rng), N(rng));  // pixel noise
    t.xyz += 0.05 * Eigen::Vector3d(N(rng), N(rng), N(rng));
  }
  for (int c = 1; c < 6; ++c) {
    noisy.poses[c].rotation += 0.01 * Eigen::Vector3d(N(rng), N(rng), N(rng));
    if (c != 5) noisy.poses[c].translation += 0.03 * Eigen::Vector3d(N(rng), N(rng), N(rng));
  }
  noisy.camera.f = 330;  // 10 % off
  // Gauge: camera 0 fixed; camera 5 keeps its largest translation coordinate (the scale).
  BundleOptions o;
  const BundleReport r = bundle_adjust(noisy, o);
  EXPECT_GT(r.initial_rms_px, 5.0);
  EXPECT_LT(r.final_rms_px, 0.4);  // ≈ the 0.3 px noise (√2·0.3 per 2-D residual is ~0.42 total)
  EXPECT_NEAR(noisy.camera.f, 300, 3);
  for (int c = 0; c < 6; ++c) {
    EXPECT_LT((camera_centre(noisy.poses[c]) - camera_centre(truth.poses[c])).norm(), 0.02) << c;
    EXPECT_LT((noisy.poses[c].rotation - truth.poses[c].rotation).norm(), 5e-3) << c;  // start: ~0.017
  }
  // Depth noise of a point at 5 m: z² σ / (f b) ≈ 0.03 m for 0.3 px and a 0.8 m baseline.
  std::vector<double> err;
  for (size_t i = 0; i < truth.tracks.size(); ++i) err.push_back((noisy.tracks[i].xyz - truth.tracks[i].xyz).norm());
  std::sort(err.begin(), err.end());
  EXPECT_LT(err[err.size() / 2], 0.06);  // start: ~0.085
  EXPECT_LT(err.back(), 0.3);
}

TEST(BundleAdjustment, RobustLossAndFilterRemoveGrossOutliers) {
  std::mt19937 rng(5);
  SfmState s = make_truth(rng, 5, 200);
  int corrupted = 0;
  for (size_t i = 0; i < s.tracks.size(); i += 10) {
    s.tracks[i].obs[1].xy += Eigen::Vector2d(25, -18);
    ++corrupted;
  }
  bundle_adjust(s, BundleOptions{});
  const int dropped = filter_reprojection(s, 2.0, 0.0);
  EXPECT_GE(dropped, corrupted);
  EXPECT_LE(dropped, corrupted + 5);
  const BundleReport r = bundle_adjust(s, BundleOptions{});
  EXPECT_LT(r.final_rms_px, 0.05);
}

// Half of camera 2's observations are pulled 0.8 px one way (as blur pulls flow tracks), the
// other half are exact. With equal weights the adjustment splits the difference; weighting the
// exact ones 10x must fit them far closer than the pulled ones and turn camera 2 back towards the
// truth.
TEST(BundleAdjustment, ObservationWeightsDecideBetweenDisagreeingObservations) {
  struct Outcome {
    double exact_px, pulled_px, rotation_error;
  };
  auto run = [](float weight) {
    std::mt19937 rng(11);
    const SfmState truth = make_truth(rng, 5, 300);
    SfmState s = truth;
    for (size_t i = 0; i < s.tracks.size(); ++i)
      for (auto& o : s.tracks[i].obs)
        if (o.image == 2) {
          if (i % 2)
            o.xy.x() += 0.8;
          else
            o.weight = weight;
        }
    BundleOptions b;
    b.refine_focal = false;
    bundle_adjust(s, b);
    Outcome out{0, 0, (s.poses[2].rotation - truth.poses[2].rotation).norm()};
    for (size_t i = 0; i < s.tracks.size(); ++i)
      for (const auto& o : s.tracks[i].obs)
        if (o.image == 2) (i % 2 ? out.pulled_px : out.exact_px) += reprojection_error(s, s.tracks[i], o);
    return out;
  };
  const Outcome equal = run(1.0f), weighted = run(10.0f);
  EXPECT_NEAR(equal.exact_px, equal.pulled_px, 0.05 * equal.pulled_px);
  EXPECT_LT(weighted.exact_px, 0.2 * weighted.pulled_px);
  EXPECT_LT(weighted.rotation_error, 0.6 * equal.rotation_error);
}

TEST(Geometry, DltTriangulationAndDistortionRoundTrip) {
  SfmCamera cam{200, 80, 60, -0.08, 160, 120};
  SfmPose a, b;
  a.registered = b.registered = true;
  b.rotation = Eigen::Vector3d(0, 0.1, 0);
  b.translation = Eigen::Vector3d(-0.5, 0, 0.05);
  const Eigen::Vector3d X(0.3, -0.2, 4);
  SfmState s;
  s.camera = cam;
  s.poses = {a, b};
  SfmTrack t;
  for (int i = 0; i < 2; ++i) {
    SfmObservation o;
    o.image = i;
    o.xy = *project(cam, s.poses[i], X);
    t.obs.push_back(o);
  }
  ASSERT_TRUE(triangulate_track(s, t, TriangulationCheck{1.0 * M_PI / 180, 0.01}));
  EXPECT_LT((t.xyz - X).norm(), 1e-6);
  // pixel -> normalised inverts the radial distortion of project().
  const Eigen::Vector2d n = pixel_to_normalized(cam, t.obs[0].xy);
  EXPECT_NEAR(n.x(), X.x() / X.z(), 1e-9);
  EXPECT_NEAR(n.y(), X.y() / X.z(), 1e-9);
  // Too small an angle is rejected: a point far away.
  SfmTrack far = t;
  const Eigen::Vector3d Xf(0.3, -0.2, 400);
  for (int i = 0; i < 2; ++i) far.obs[i].xy = *project(cam, s.poses[i], Xf);
  far.has_point = false;
  EXPECT_FALSE(triangulate_track(s, far, TriangulationCheck{1.5 * M_PI / 180, 1.0}));
}

// A failed PnP puts a camera tens of metres from a ring of cameras 0.3 m apart: that camera
// alone is flagged; the gauge and scale images never are.
TEST(FarCameras, FlagsOnlyTheCameraThatJumpedAway) {
  SfmState s;
  s.poses.resize(10);
  for (int i = 0; i < 10; ++i) {
    const double a = 2 * M_PI * i / 10;
    const Eigen::Vector3d c(std::cos(a), std::sin(a), 0.1 * i);  // ~0.6 m apart
    SfmPose& p = s.poses[i];
    p.rotation = Eigen::Vector3d(0.1 * i, -0.05 * i, 0.02);
    p.translation = -math::so3_exp<double>(p.rotation) * c;
    p.registered = i != 9;
  }
  s.gauge_image = 0, s.scale_image = 1;
  EXPECT_TRUE(far_cameras(s, 8.0).empty());
  const Eigen::Vector3d far_c(46.0, 6.7, -188.0);
  s.poses[4].translation = -math::so3_exp<double>(s.poses[4].rotation) * far_c;
  EXPECT_EQ(far_cameras(s, 8.0), std::vector<int>{4});
  s.poses[0].translation = -math::so3_exp<double>(s.poses[0].rotation) * far_c * 2.0;  // the gauge
  EXPECT_EQ(far_cameras(s, 8.0), std::vector<int>{4});
  EXPECT_TRUE(far_cameras(s, 0.0).empty());  // off
}

}  // namespace
}  // namespace prism3d::sfm
