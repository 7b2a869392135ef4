#pragma once
// Camera shake during one exposure: a random smooth, non-linear curve in se(3) (cubic in time,
// random direction, curvature and speed per view), applied in the camera frame:
// T_wc(s) = T_wc,mid · Exp(ξ(s)), s in [-1/2, 1/2] across the burst, ξ(0) = 0.
#include <cstdint>

#include "core/synth/pose.hpp"

namespace prism3d::synth {

struct ShakeCurve {
  Vector6d c1 = Vector6d::Zero(), c2 = Vector6d::Zero(), c3 = Vector6d::Zero();  // ξ(s) = c1 s + c2 s² + c3 s³

  Vector6d xi(double s) const { return c1 * s + c2 * (s * s) + c3 * (s * s * s); }
  // u in [0, 1] across the burst; u = 0.5 is the mid-exposure (GT) pose.
  Eigen::Isometry3d pose(const Eigen::Isometry3d& mid_c2w, double u) const { return mid_c2w * se3_exp(xi(u - 0.5)); }
};

// trans: typical translation extent over the whole burst (scene units); rot_deg: typical rotation
// extent in degrees. Each view draws its own speed (0.6..1.4 ×), direction and bend.
ShakeCurve random_shake(std::uint64_t seed, double trans, double rot_deg);

}  // namespace prism3d::synth
