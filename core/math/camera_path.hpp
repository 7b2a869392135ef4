#pragma once
// Camera paths for fly-through videos and the studio's framing: how a set of cameras sits in a
// scene (around an object, inside a room, facing forward), a smooth path through a sequence of
// poses, and an orbit that stays where the cameras were. Poses are camera-to-world 4x4 matrices
// in the OpenCV convention (x right, y down, z forward).
#include <Eigen/Core>
#include <span>
#include <vector>

#include "core/common/enum_names.hpp"

namespace prism3d::math {

// kOutside: the cameras surround what they look at (an object); kInside: the scene surrounds
// the cameras (a room); kForward: the cameras all look the same way (LLFF-like).
enum class CameraLayout { kOutside, kInside, kForward };
PRISM3D_ENUM_NAMES(CameraLayout, {CameraLayout::kOutside, "outside"}, {CameraLayout::kInside, "inside"},
                   {CameraLayout::kForward, "forward"})

struct CameraRig {
  CameraLayout layout = CameraLayout::kOutside;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();    // the point the optical axes pass closest to
  Eigen::Vector3d up = -Eigen::Vector3d::UnitY();      // mean camera up (-y), unit
  Eigen::Vector3d forward = Eigen::Vector3d::UnitZ();  // mean viewing direction, unit
  Eigen::Vector3d camera_centroid = Eigen::Vector3d::Zero();
  double camera_radius = 1;  // median distance of the camera centres from `centre`
  double scene_radius = 1;   // median distance of the scene points from `centre`
};

// Classifies the cameras T_wc against the scene points (x,y,z triples, e.g. Gaussian means;
// may be empty: then a scene cannot be "inside"). Needs at least one camera.
CameraRig analyse_cameras(std::span<const Eigen::Matrix4d> T_wc, std::span<const float> points_xyz);

// `frames` poses at constant speed along a C1 curve through every key in order (centripetal
// Catmull-Rom for the centres, the same spline on rotation vectors relative to each segment's
// start for the orientations): the first frame is keys.front(), the last keys.back().
std::vector<Eigen::Matrix4d> interpolate_poses(std::span<const Eigen::Matrix4d> keys, int frames);

// `frames` poses on a closed circle, each looking at the rig's centre, starting near the first
// camera. kOutside: at the cameras' distance and mean height. kInside: inside the convex hull of
// the camera centres (projected on the orbit plane), so it never leaves the room. kForward: a
// circle in the cameras' plane as wide as their spread, looking at the centre ahead.
std::vector<Eigen::Matrix4d> orbit_poses(const CameraRig& rig, std::span<const Eigen::Matrix4d> T_wc, int frames);

// A camera-to-world pose at eye looking at target with the image's up along `up`.
Eigen::Matrix4d look_at_pose(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);

}  // namespace prism3d::math
