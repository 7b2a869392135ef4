// Camera paths: the layout of synthetic rigs (a ring inside a room, a ring around an object, a
// forward-facing spiral) over several seeds and sizes; orbits that stay inside the room's camera
// hull and look at the centre; interpolation through every key at constant speed.
#include <gtest/gtest.h>

#include <random>

#include "core/common/error.hpp"
#include "core/math/camera_path.hpp"
#include "core/math/so3.hpp"

namespace prism3d::math {
namespace {

const Eigen::Vector3d kUp(0, 0, 1);  // z-up world, as the synth presets

struct Rig {
  std::vector<Eigen::Matrix4d> cams;
  std::vector<float> points;
};

void add_point(Rig& r, const Eigen::Vector3d& p) {
  for (int a = 0; a < 3; ++a) r.points.push_back(float(p[a]));
}

// n cameras on a ring of radius 0.9 at height 1.2, each looking through the centre at the far
// wall of a 6 x 6 x 2.5 room.
Rig room(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> jitter(0, 0.02);
  Rig r;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    const Eigen::Vector3d eye(0.9 * std::cos(a) + jitter(rng), 0.9 * std::sin(a) + jitter(rng), 1.2 + jitter(rng));
    r.cams.push_back(look_at_pose(eye, Eigen::Vector3d(-2 * std::cos(a), -2 * std::sin(a), 1.2), kUp));
  }
  std::uniform_real_distribution<double> u(-3, 3), h(0, 2.5);
  for (int i = 0; i < 2000; ++i) {
    const int wall = i % 4;
    const double s = u(rng);
    add_point(r, wall == 0   ? Eigen::Vector3d(3, s, h(rng))
                 : wall == 1 ? Eigen::Vector3d(-3, s, h(rng))
                 : wall == 2 ? Eigen::Vector3d(s, 3, h(rng))
                             : Eigen::Vector3d(s, -3, h(rng)));
  }
  return r;
}

// n cameras at radius 3, height 1.5, around an object of radius 0.5 at (0, 0, 0.8).
Rig object(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 0.25), jitter(0, 0.05);
  Rig r;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n + jitter(rng);
    r.cams.push_back(look_at_pose(Eigen::Vector3d(3 * std::cos(a), 3 * std::sin(a), 1.5 + jitter(rng)),
                                  Eigen::Vector3d(0, 0, 0.8), kUp));
  }
  for (int i = 0; i < 1000; ++i) add_point(r, Eigen::Vector3d(g(rng), g(rng), 0.8 + g(rng)));
  return r;
}

// n cameras on a small spiral in the x-z plane, all looking along +y at trees 3..8 ahead.
Rig forward(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(-3, 3), y(3, 8), z(0, 2);
  Rig r;
  for (int k = 0; k < n; ++k) {
    const double a = 0.9 * k, rad = 0.05 + 0.15 * k / n;
    const Eigen::Vector3d eye(rad * std::cos(a), 0, 1 + rad * std::sin(a));
    r.cams.push_back(look_at_pose(eye, eye + Eigen::Vector3d(0.02 * std::sin(a), 1, 0), kUp));
  }
  for (int i = 0; i < 1000; ++i) add_point(r, Eigen::Vector3d(x(rng), y(rng), z(rng)));
  return r;
}

Eigen::Vector3d centre(const Eigen::Matrix4d& T) { return T.block<3, 1>(0, 3); }
Eigen::Vector3d axis(const Eigen::Matrix4d& T) { return T.block<3, 1>(0, 2); }

TEST(CameraPath, ClassifiesRoomObjectAndForwardRigs) {
  for (unsigned seed : {1u, 2u, 3u})
    for (int n : {6, 12, 20}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " views " + std::to_string(n));
      const Rig r = room(n, seed);
      const CameraRig a = analyse_cameras(r.cams, r.points);
      EXPECT_EQ(a.layout, CameraLayout::kInside);
      EXPECT_LT((a.centre - Eigen::Vector3d(0, 0, 1.2)).norm(), 0.1);
      EXPECT_GT(a.up.dot(kUp), 0.99);
      const Rig o = object(n, seed);
      const CameraRig b = analyse_cameras(o.cams, o.points);
      EXPECT_EQ(b.layout, CameraLayout::kOutside);
      EXPECT_LT((b.centre - Eigen::Vector3d(0, 0, 0.8)).norm(), 0.15);
      EXPECT_NEAR(b.camera_radius, std::hypot(3.0, 0.7), 0.2);
      const Rig f = forward(n, seed);
      const CameraRig c = analyse_cameras(f.cams, f.points);
      EXPECT_EQ(c.layout, CameraLayout::kForward);
      EXPECT_GT((c.centre - c.camera_centroid).dot(Eigen::Vector3d::UnitY()), 2.5);  // ahead, in the scene
    }
  // Without scene points nothing can surround the cameras.
  EXPECT_EQ(analyse_cameras(room(8, 1).cams, {}).layout, CameraLayout::kOutside);
  EXPECT_THROW(analyse_cameras({}, {}), Error);
}

TEST(CameraPath, RoomOrbitStaysInsideTheCameraHullAndLooksAtTheCentre) {
  for (unsigned seed : {4u, 5u})
    for (int n : {5, 8, 16}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " views " + std::to_string(n));
      const Rig r = room(n, seed);
      const CameraRig rig = analyse_cameras(r.cams, r.points);
      ASSERT_EQ(rig.layout, CameraLayout::kInside);
      const auto path = orbit_poses(rig, r.cams, 48);
      ASSERT_EQ(path.size(), 48u);
      // The inscribed circle of a regular n-gon of radius 0.9, less the jitter.
      const double inside = 0.9 * std::cos(M_PI / n) - 0.06;
      for (const auto& T : path) {
        const Eigen::Vector3d d = centre(T) - rig.centre;
        EXPECT_LT(std::hypot(d.x(), d.y()), inside);
        EXPECT_GT(std::hypot(d.x(), d.y()), 0.1);  // a circle, not a point
        EXPECT_NEAR(d.z(), 0.0, 0.05);             // at the cameras' height
        const Eigen::Vector3d to_centre = (rig.centre - centre(T)).normalized();
        EXPECT_GT(axis(T).dot(Eigen::Vector3d(to_centre.x(), to_centre.y(), 0).normalized()), 0.999);
        EXPECT_LT((T.topLeftCorner<3, 3>().transpose() * T.topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).norm(),
                  1e-9);
        EXPECT_LT((T.block<3, 1>(0, 1).dot(kUp)), -0.99);  // image up is world up: no roll
      }
      // Starts on the first camera's side and closes on itself.
      EXPECT_GT((centre(path[0]) - rig.centre).normalized().dot((centre(r.cams[0]) - rig.centre).normalized()), 0.95);
      EXPECT_LT((centre(path.back()) - centre(path[0])).norm(), 2 * M_PI * 0.9 / 48 * 1.2);
    }
}

TEST(CameraPath, ObjectAndForwardOrbitsKeepTheCentreInView) {
  const Rig o = object(10, 7);
  const CameraRig a = analyse_cameras(o.cams, o.points);
  for (const auto& T : orbit_poses(a, o.cams, 30)) {
    EXPECT_GT(axis(T).dot((a.centre - centre(T)).normalized()), 0.9999);
    const Eigen::Vector3d d = centre(T) - a.centre;
    EXPECT_NEAR(std::hypot(d.x(), d.y()), 3.0, 0.2);  // at the cameras' distance
  }
  const Rig f = forward(12, 7);
  const CameraRig b = analyse_cameras(f.cams, f.points);
  for (const auto& T : orbit_poses(b, f.cams, 30)) {
    EXPECT_GT(axis(T).dot((b.centre - centre(T)).normalized()), 0.9999);
    EXPECT_LT((centre(T) - b.camera_centroid).norm(), 0.25);  // within the rig's spread
  }
}

TEST(CameraPath, InterpolationPassesThroughTheKeysAtConstantSpeed) {
  for (unsigned seed : {1u, 9u}) {
    // An uneven, curved sequence: ring poses with random spacing and some turning in place.
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> step(0.2, 0.7);
    std::vector<Eigen::Matrix4d> keys;
    double a = 0;
    for (int k = 0; k < 7; ++k, a += step(rng))
      keys.push_back(
          look_at_pose(Eigen::Vector3d(2 * std::cos(a), 2 * std::sin(a), 0.1 * k), Eigen::Vector3d::Zero(), kUp));
    const int frames = 90;
    const auto path = interpolate_poses(keys, frames);
    ASSERT_EQ(path.size(), size_t(frames));
    EXPECT_EQ(path.front(), keys.front());
    EXPECT_EQ(path.back(), keys.back());
    std::vector<double> steps;
    for (int k = 1; k < frames; ++k) {
      const Eigen::Matrix3d dR = path[k - 1].topLeftCorner<3, 3>().transpose() * path[k].topLeftCorner<3, 3>();
      steps.push_back((centre(path[k]) - centre(path[k - 1])).norm() + 2.0 * so3_log<double>(dR).norm());
      EXPECT_LT(
          (path[k].topLeftCorner<3, 3>().transpose() * path[k].topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity())
              .norm(),
          1e-9);
    }
    const double lo = *std::min_element(steps.begin(), steps.end()), hi = *std::max_element(steps.begin(), steps.end());
    EXPECT_GT(lo, 0.7 * hi) << "speed varies from " << lo << " to " << hi;
    // Every key lies on the path: some frame is within one step of it, in position and direction.
    for (const auto& K : keys) {
      double best = 1e9;
      for (const auto& T : path) best = std::min(best, (centre(T) - centre(K)).norm() + (axis(T) - axis(K)).norm());
      EXPECT_LT(best, hi) << "key at " << centre(K).transpose();
    }
  }
  // Two keys: a straight line at even spacing.
  const Eigen::Matrix4d A = look_at_pose(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 1, 0), kUp);
  const Eigen::Matrix4d B = look_at_pose(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1, 0), kUp);
  const std::vector<Eigen::Matrix4d> two{A, B};
  const auto line = interpolate_poses(two, 5);
  for (int k = 0; k < 5; ++k) EXPECT_LT((centre(line[k]) - Eigen::Vector3d(0.25 * k, 0, 0)).norm(), 1e-6);
  EXPECT_EQ(interpolate_poses(std::vector<Eigen::Matrix4d>{A}, 3).size(), 3u);
  EXPECT_THROW(interpolate_poses(two, 0), Error);
}

}  // namespace
}  // namespace prism3d::math
