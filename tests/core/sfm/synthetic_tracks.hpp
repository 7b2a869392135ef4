#pragma once
// Tracks with a known camera for tests of the incremental SfM that do not need images: a
// sideways camera path in front of a deep point cloud, 0.3 px observation noise.
#include <random>

#include "core/math/so3.hpp"
#include "core/sfm/geometry.hpp"
#include "core/sfm/sfm_state.hpp"

namespace prism3d::sfm::test {

struct SyntheticTracks {
  SfmState truth;  // camera and poses
  SfmState state;  // the same camera, unregistered poses, the tracks
};

inline SyntheticTracks synthetic_tracks(double focal, int cameras, int points, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  std::normal_distribution<double> noise(0, 0.3);
  SyntheticTracks out;
  SfmState& truth = out.truth;
  truth.camera = SfmCamera{focal, 160, 120, 0, 320, 240};
  for (int c = 0; c < cameras; ++c) {
    SfmPose p;
    p.rotation = Eigen::Vector3d(0.02 * U(rng), 0.25 * (c - cameras / 2.0) / cameras, 0.02 * U(rng));
    const Eigen::Vector3d centre(1.2 * (c - cameras / 2.0) / cameras, 0.05 * U(rng), 0.05 * U(rng));
    p.translation = -math::so3_exp<double>(p.rotation) * centre;
    p.registered = true;
    truth.poses.push_back(p);
  }
  SfmState& s = out.state;
  s.camera = truth.camera;
  s.poses.assign(cameras, SfmPose{});
  for (int i = 0; i < points; ++i) {
    const Eigen::Vector3d X(3 * U(rng), 2 * U(rng), 6 + 2 * U(rng));
    SfmTrack t;
    for (int c = 0; c < cameras; ++c) {
      const auto px = project(truth.camera, truth.poses[c], X);
      if (!px || px->x() < 0 || px->y() < 0 || px->x() > 320 || px->y() > 240) continue;
      SfmObservation o;
      o.image = c;
      o.xy = *px + Eigen::Vector2d(noise(rng), noise(rng));
      t.obs.push_back(o);
    }
    if (t.obs.size() >= 2) s.tracks.push_back(t);
  }
  return out;
}

}  // namespace prism3d::sfm::test
