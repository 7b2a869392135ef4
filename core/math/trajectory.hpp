#pragma once
// Camera motion during one exposure (docs/method.md#exposure-trajectory): a reference camera-to-world
// pose T_wc,init and small se(3) knot deltas that the trainer optimises. pose(u) gives T_wc(u) for u ∈ [0, 1];
// backward() maps per-pose gradients (right perturbations of T_wc) to knot gradients.
#include <Eigen/Core>
#include <memory>
#include <random>
#include <span>
#include <string_view>
#include <vector>

#include "core/common/enum_names.hpp"
#include "core/math/se3.hpp"

namespace prism3d::math {

// The exposure-trajectory models (--traj).
enum class TrajectoryKind { kBezier, kSpline, kLinear, kStatic };
PRISM3D_ENUM_NAMES(TrajectoryKind, {TrajectoryKind::kBezier, "bezier"}, {TrajectoryKind::kSpline, "spline"},
                   {TrajectoryKind::kLinear, "linear"}, {TrajectoryKind::kStatic, "static"})
// A TrajectoryKind name, or "cubic_bspline" (what Trajectory::kind() calls a spline); throws
// prism3d::Error otherwise.
TrajectoryKind trajectory_kind(std::string_view name);

using PoseJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

class Trajectory {
 public:
  Trajectory(const Eigen::Matrix4d& T_wc_init, int num_knots, bool recentre);
  virtual ~Trajectory() = default;

  virtual std::string_view kind() const = 0;
  virtual std::unique_ptr<Trajectory> clone() const = 0;

  // Camera-to-world pose at normalised exposure time u.
  virtual Eigen::Matrix4d pose(double u) const;
  // n poses at u_k = k/(n−1); n = 1 gives the mid-exposure pose u = 0.5.
  std::vector<Eigen::Matrix4d> poses(int n) const;
  static std::vector<double> sample_times(int n);

  // dL/dparams (size num_params) from dL/dε_k, where ε_k is a RIGHT perturbation of the pose at
  // u_k: T_wc(u_k) ← T_wc(u_k)·Exp(ε_k). u and dL_deps have the same length.
  virtual std::vector<double> backward(std::span<const double> u, std::span<const Vector6d> dL_deps) const;
  // ∂ε/∂params at u (6 × num_params), recentring included.
  PoseJacobian pose_jacobian(double u) const;

  // Relative motion Δ(u) before recentring, and its right-perturbation Jacobian (6 × num_params).
  virtual Eigen::Matrix4d delta(double u) const = 0;
  virtual PoseJacobian delta_jacobian(double u) const = 0;

  int num_knots() const { return num_knots_; }
  int num_params() const { return static_cast<int>(params_.size()); }
  std::vector<double>& params() { return params_; }
  const std::vector<double>& params() const { return params_; }
  const Eigen::Matrix4d& reference_pose() const { return T_wc_init_; }
  void set_reference_pose(const Eigen::Matrix4d& T_wc_init) { T_wc_init_ = T_wc_init; }
  bool recentre() const { return recentre_; }
  void set_recentre(bool on) { recentre_ = on; }

  // Moves the knots to the nearest (least squares) straight, constant-speed motion. The blur
  // only constrains the set of poses an exposure visits, not their order, so a free curve
  // started at one pose often folds (out and back, u = ½ at one end); the trainer keeps the
  // curve straight for a warm-up so it opens monotonically, then frees it.
  void project_to_straight_motion();
  // Knots ~ N(0, σ²) (non-zero so nothing starts exactly at a series/closed-form seam).
  void init_random(std::mt19937& rng, double sigma = 1e-5);

 private:
  Eigen::Matrix4d T_wc_init_;
  int num_knots_;
  bool recentre_;
  std::vector<double> params_;
};

// control_points is the number of Bézier knots (M+1 ≥ 1, default 9); linear (2 knots), spline (4)
// and static (0) ignore it. Throws prism3d::Error for a bad knot count.
std::unique_ptr<Trajectory> make_trajectory(TrajectoryKind kind, int control_points, const Eigen::Matrix4d& T_wc_init,
                                            bool recentre = false);
// The same by name (trajectory_kind); throws prism3d::Error for an unknown one.
std::unique_ptr<Trajectory> make_trajectory(std::string_view kind, int control_points, const Eigen::Matrix4d& T_wc_init,
                                            bool recentre = false);

// The rasterizer gives dL/dδ for a LEFT perturbation of the world-to-camera V ← Exp(δ)V. Since
// T_wc ← T_wc·Exp(ε) ⇔ V ← Exp(−ε)V, the trajectory's dL/dε = −dL/dδ.
inline Vector6d world_to_camera_left_to_c2w_right(const Vector6d& d_delta) { return -d_delta; }

}  // namespace prism3d::math
