// Trajectory base (sampling, recentring, backward) and the factory.
#include "core/math/trajectory.hpp"

#include <string>

#include "core/common/error.hpp"
#include "core/math/trajectory_kinds.hpp"

namespace prism3d::math {

Trajectory::Trajectory(const Eigen::Matrix4d& T_wc_init, int num_knots, bool recentre)
    : T_wc_init_(T_wc_init), num_knots_(num_knots), recentre_(recentre), params_(6 * num_knots, 0.0) {}

Eigen::Matrix4d Trajectory::pose(double u) const {
  const Eigen::Matrix4d D = delta(u);
  if (!recentre_) return T_wc_init_ * D;
  return T_wc_init_ * se3_inverse<double>(delta(0.5)) * D;
}

std::vector<double> Trajectory::sample_times(int n) {
  if (n <= 0) return {};
  if (n == 1) return {0.5};
  std::vector<double> u(n);
  for (int k = 0; k < n; ++k) u[k] = static_cast<double>(k) / (n - 1);
  return u;
}

std::vector<Eigen::Matrix4d> Trajectory::poses(int n) const {
  std::vector<Eigen::Matrix4d> out;
  for (double u : sample_times(n)) out.push_back(pose(u));
  return out;
}

PoseJacobian Trajectory::pose_jacobian(double u) const {
  PoseJacobian J = delta_jacobian(u);
  if (!recentre_ || num_params() == 0) return J;
  // T = T0 Δ(½)⁻¹ Δ(u): a right perturbation ε_h of Δ(½) moves T by −Ad(Δ(u)⁻¹Δ(½)) ε_h.
  const Eigen::Matrix4d rel = se3_inverse<double>(delta(u)) * delta(0.5);
  J -= se3_adjoint<double>(rel) * delta_jacobian(0.5);
  return J;
}

std::vector<double> Trajectory::backward(std::span<const double> u, std::span<const Vector6d> dL_deps) const {
  if (u.size() != dL_deps.size())
    throw Error("Trajectory::backward: " + std::to_string(u.size()) + " times but " + std::to_string(dL_deps.size()) +
                " pose gradients");
  Eigen::VectorXd g = Eigen::VectorXd::Zero(num_params());
  if (num_params() > 0)
    for (std::size_t k = 0; k < u.size(); ++k) g += pose_jacobian(u[k]).transpose() * dL_deps[k];
  return std::vector<double>(g.data(), g.data() + g.size());
}

void Trajectory::init_random(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  for (double& p : params_) p = n(rng);
}

void Trajectory::project_to_straight_motion() {
  const int K = num_knots_;
  if (K < 3) return;  // static has no knots; two knots are a straight motion already
  // Least-squares line over the knot index, per coordinate: Bernstein and uniform B-spline
  // bases both reproduce linear functions, so knots in arithmetic progression give the
  // straight, constant-speed motion Exp(a + u (b − a)) (to first order for the product form).
  const double jm = 0.5 * (K - 1);
  double sjj = 0;
  for (int j = 0; j < K; ++j) sjj += (j - jm) * (j - jm);
  for (int c = 0; c < 6; ++c) {
    double mean = 0, slope = 0;
    for (int j = 0; j < K; ++j) mean += params_[6 * j + c];
    mean /= K;
    for (int j = 0; j < K; ++j) slope += (j - jm) * params_[6 * j + c];
    slope /= sjj;
    for (int j = 0; j < K; ++j) params_[6 * j + c] = mean + slope * (j - jm);
  }
}

TrajectoryKind trajectory_kind(std::string_view name) {
  if (name == "cubic_bspline") return TrajectoryKind::kSpline;
  try {
    return from_string<TrajectoryKind>(name);
  } catch (const Error& e) {
    throw Error(std::string("trajectory kind: ") + e.what());
  }
}

std::unique_ptr<Trajectory> make_trajectory(TrajectoryKind kind, int control_points, const Eigen::Matrix4d& T_wc_init,
                                            bool recentre) {
  switch (kind) {
    case TrajectoryKind::kStatic: return std::make_unique<StaticTrajectory>(T_wc_init);
    case TrajectoryKind::kLinear: return std::make_unique<LinearTrajectory>(T_wc_init, recentre);
    case TrajectoryKind::kSpline: return std::make_unique<CubicBsplineTrajectory>(T_wc_init, recentre);
    case TrajectoryKind::kBezier: break;
  }
  if (control_points < 1 || control_points > 64)
    throw Error("trajectory 'bezier': control points must be in [1, 64], got " + std::to_string(control_points));
  return std::make_unique<BezierTrajectory>(T_wc_init, control_points, recentre);
}

std::unique_ptr<Trajectory> make_trajectory(std::string_view kind, int control_points, const Eigen::Matrix4d& T_wc_init,
                                            bool recentre) {
  return make_trajectory(trajectory_kind(kind), control_points, T_wc_init, recentre);
}

}  // namespace prism3d::math
