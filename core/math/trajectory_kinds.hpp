#pragma once
// The concrete exposure trajectories behind make_trajectory (one .cpp each). Most code should use
// the Trajectory interface; these are visible for tests and for code that needs a kind's details.
#include "core/math/trajectory.hpp"

namespace prism3d::math {

// No motion: pose(u) = T_wc,init, no parameters.
class StaticTrajectory final : public Trajectory {
 public:
  explicit StaticTrajectory(const Eigen::Matrix4d& T_wc_init) : Trajectory(T_wc_init, 0, false) {}
  std::string_view kind() const override { return "static"; }
  std::unique_ptr<Trajectory> clone() const override { return std::make_unique<StaticTrajectory>(*this); }
  Eigen::Matrix4d delta(double u) const override;
  PoseJacobian delta_jacobian(double u) const override;
};

// Two knots: translation lerp and rotation slerp (split R³×SO(3), as BAD-Gaussians "linear").
class LinearTrajectory final : public Trajectory {
 public:
  LinearTrajectory(const Eigen::Matrix4d& T_wc_init, bool recentre) : Trajectory(T_wc_init, 2, recentre) {}
  std::string_view kind() const override { return "linear"; }
  std::unique_ptr<Trajectory> clone() const override { return std::make_unique<LinearTrajectory>(*this); }
  Eigen::Matrix4d delta(double u) const override;
  PoseJacobian delta_jacobian(double u) const override;
};

// Four knots: cumulative uniform cubic B-spline on R³×SO(3) (docs/method.md#trajectory-kinds).
class CubicBsplineTrajectory final : public Trajectory {
 public:
  CubicBsplineTrajectory(const Eigen::Matrix4d& T_wc_init, bool recentre) : Trajectory(T_wc_init, 4, recentre) {}
  std::string_view kind() const override { return "cubic_bspline"; }
  std::unique_ptr<Trajectory> clone() const override { return std::make_unique<CubicBsplineTrajectory>(*this); }
  Eigen::Matrix4d delta(double u) const override;
  PoseJacobian delta_jacobian(double u) const override;
};

// M+1 knots: Δ(u) = Π_j Exp(B_j(u) ξ_j), the PRISM3D default (docs/method.md#exposure-trajectory, 9 knots).
class BezierTrajectory final : public Trajectory {
 public:
  BezierTrajectory(const Eigen::Matrix4d& T_wc_init, int num_knots, bool recentre)
      : Trajectory(T_wc_init, num_knots, recentre) {}
  std::string_view kind() const override { return "bezier"; }
  std::unique_ptr<Trajectory> clone() const override { return std::make_unique<BezierTrajectory>(*this); }
  Eigen::Matrix4d delta(double u) const override;
  PoseJacobian delta_jacobian(double u) const override;
};

// ∂ε/∂params (6 × 6·num_knots) of split_spline_delta (trajectory_curves.hpp) for a right
// perturbation ε of Δ(u).
PoseJacobian split_spline_jacobian(const double* params, int num_knots, const double* tw, const double* rw);

}  // namespace prism3d::math
