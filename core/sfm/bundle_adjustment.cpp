// Ceres bundle adjustment with autodiff reprojection residuals.
#include "core/sfm/bundle_adjustment.hpp"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include "core/math/so3.hpp"

namespace prism3d::sfm {
namespace {

struct Reprojection {
  Reprojection(const Eigen::Vector2d& xy, double cx, double cy) : xy_(xy), cx_(cx), cy_(cy) {}

  template <class T>
  bool operator()(const T* pose, const T* point, const T* focal, const T* k1, T* residual) const {
    const math::Vec3<T> w(pose[0], pose[1], pose[2]);
    const math::Vec3<T> X(point[0], point[1], point[2]);
    const math::Vec3<T> p = math::so3_exp<T>(w) * X + math::Vec3<T>(pose[3], pose[4], pose[5]);
    // A point behind the camera gives a large but finite residual so the robust loss sheds it.
    const T z = p.z() > T(1e-6) ? p.z() : T(1e-6);
    const T u = p.x() / z, v = p.y() / z;
    const T d = T(1) + k1[0] * (u * u + v * v);
    residual[0] = focal[0] * d * u + T(cx_) - T(xy_.x());
    residual[1] = focal[0] * d * v + T(cy_) - T(xy_.y());
    return true;
  }

  Eigen::Vector2d xy_;
  double cx_, cy_;
};

}  // namespace

BundleReport bundle_adjust(SfmState& state, const BundleOptions& options) {
  // Ceres reports each rejected Levenberg-Marquardt step ("Linear solver failure ... not
  // positive definite") as a glog warning; the solver raises its damping and goes on, so on the
  // user's terminal these are noise between the progress lines. Errors still print.
  static std::once_flag quiet_glog;
  std::call_once(quiet_glog, [] { FLAGS_minloglevel = google::GLOG_ERROR; });
  BundleReport report;
  std::vector<Eigen::Matrix<double, 6, 1>> poses(state.poses.size());
  for (size_t i = 0; i < state.poses.size(); ++i) {
    poses[i].head<3>() = state.poses[i].rotation;
    poses[i].tail<3>() = state.poses[i].translation;
  }
  double focal = state.camera.f, k1 = state.camera.k1;

  // One loss object shared by every residual, so Ceres must not delete it.
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  auto loss_owner = std::make_unique<ceres::HuberLoss>(options.huber_px);
  ceres::LossFunction* loss = loss_owner.get();
  std::map<float, std::unique_ptr<ceres::LossFunction>> weighted;  // by observation weight
  auto loss_for = [&](float w) -> ceres::LossFunction* {
    if (w == 1.0f) return loss;
    auto& l = weighted[w];
    if (!l) l = std::make_unique<ceres::ScaledLoss>(loss, w, ceres::DO_NOT_TAKE_OWNERSHIP);
    return l.get();
  };
  ceres::Problem shared(problem_options);

  std::vector<bool> used(state.poses.size(), false);
  for (auto& track : state.tracks) {
    if (!track.has_point) continue;
    for (const auto& o : track.obs) {
      if (!o.inlier || !state.poses[o.image].registered) continue;
      auto* cost = new ceres::AutoDiffCostFunction<Reprojection, 2, 6, 3, 1, 1>(
          new Reprojection(o.xy, state.camera.cx, state.camera.cy));
      shared.AddResidualBlock(cost, loss_for(o.weight), poses[o.image].data(), track.xyz.data(), &focal, &k1);
      used[o.image] = true;
      ++report.residuals;
    }
  }
  if (report.residuals == 0) return report;

  int gauge = state.gauge_image, scale = state.scale_image;
  if (gauge < 0 || !used[gauge]) {
    gauge = -1;
    for (size_t i = 0; i < used.size(); ++i)
      if (used[i]) {
        gauge = static_cast<int>(i);
        break;
      }
  }
  if (scale < 0 || scale == gauge || !used[scale]) {
    scale = -1;
    for (size_t i = 0; i < used.size(); ++i)
      if (used[i] && static_cast<int>(i) != gauge) {
        scale = static_cast<int>(i);
        break;
      }
  }
  report.initial_rms_px = rms_reprojection_error(state);
  shared.SetParameterBlockConstant(poses[gauge].data());
  if (scale >= 0) {
    int axis = 3;
    for (int a = 4; a < 6; ++a)
      if (std::abs(poses[scale](a)) > std::abs(poses[scale](axis))) axis = a;
    shared.SetManifold(poses[scale].data(), new ceres::SubsetManifold(6, {axis}));
  }
  if (!options.refine_focal) shared.SetParameterBlockConstant(&focal);
  if (!options.refine_distortion) shared.SetParameterBlockConstant(&k1);

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_SCHUR;
  solver.max_num_iterations = options.max_iterations;
  // One thread: with two, Ceres sums the cost in a scheduling-dependent order, and on hard (level
  // 11) scenes the run-to-run difference in accepted steps moved APE between 22 % and 31 %. The
  // problems here are small (seconds); a reproducible model is worth more than the second core.
  solver.num_threads = 1;
  solver.function_tolerance = 1e-6;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &shared, &summary);

  report.iterations = static_cast<int>(summary.iterations.size());
  report.converged = summary.termination_type == ceres::CONVERGENCE;
  if (!(focal > 0) || !std::isfinite(focal)) return report;
  for (size_t i = 0; i < state.poses.size(); ++i) {
    if (!used[i]) continue;
    state.poses[i].rotation = poses[i].head<3>();
    state.poses[i].translation = poses[i].tail<3>();
  }
  state.camera.f = focal;
  state.camera.k1 = k1;
  state.gauge_image = gauge;
  state.scale_image = scale;
  report.final_rms_px = rms_reprojection_error(state);
  return report;
}

double rms_reprojection_error(const SfmState& state) {
  const double focal = state.camera.f, k1 = state.camera.k1;
  double sq = 0;
  int count = 0;
  for (const auto& track : state.tracks) {
    if (!track.has_point) continue;
    for (const auto& o : track.obs) {
      if (!o.inlier || !state.poses[o.image].registered) continue;
      const math::Vec3<double> p =
          math::so3_exp<double>(state.poses[o.image].rotation) * track.xyz + state.poses[o.image].translation;
      if (p.z() <= 0) continue;
      const double u = p.x() / p.z(), v = p.y() / p.z(), d = 1 + k1 * (u * u + v * v);
      const Eigen::Vector2d r(focal * d * u + state.camera.cx - o.xy.x(), focal * d * v + state.camera.cy - o.xy.y());
      sq += r.squaredNorm();
      ++count;
    }
  }
  return count ? std::sqrt(sq / count) : 0;
}

}  // namespace prism3d::sfm
