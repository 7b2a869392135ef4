#pragma once
// The working state of the builtin SfM: one shared camera, per-image poses and flow tracks with
// their (optional) triangulated points. Pixel coordinates here use COLMAP's convention (the
// centre of the top-left pixel is (0.5, 0.5)) at the working resolution.
#include <Eigen/Core>
#include <vector>

namespace prism3d::sfm {

struct SfmCamera {
  double f = 0;   // focal length (px), fx = fy
  double cx = 0;  // principal point, fixed at the image centre
  double cy = 0;
  double k1 = 0;  // SIMPLE_RADIAL coefficient (0 for PINHOLE)
  int width = 0;
  int height = 0;
};

struct SfmPose {
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();  // world -> camera, rotation vector
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  bool registered = false;
};

struct SfmObservation {
  int image = 0;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  float fb_error = 0;  // forward-backward error of the flow chain that found it (px)
  float weight = 1;    // of its residual in bundle adjustment
  bool inlier = true;  // false once rejected by the reprojection filter
};

struct SfmTrack {
  std::vector<SfmObservation> obs;  // at most one per image, sorted by image
  bool has_point = false;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
};

struct SfmState {
  SfmCamera camera;
  std::vector<SfmPose> poses;  // one per input image
  std::vector<SfmTrack> tracks;
  int gauge_image = -1;  // pose held fixed in bundle adjustment
  int scale_image = -1;  // one translation coordinate of this pose is held fixed
};

}  // namespace prism3d::sfm
