// Umeyama (1991) closed-form similarity between two point sets.
#include "core/eval/align.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <string>

#include "core/common/error.hpp"

namespace prism3d::eval {

Eigen::Matrix4d Similarity3::apply_pose(const Eigen::Matrix4d& T_wc) const {
  Eigen::Matrix4d out = Eigen::Matrix4d::Identity();
  out.topLeftCorner<3, 3>() = R * T_wc.topLeftCorner<3, 3>();
  out.topRightCorner<3, 1>() = apply(T_wc.topRightCorner<3, 1>());
  return out;
}

Eigen::Matrix4d Similarity3::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * R;
  m.topRightCorner<3, 1>() = t;
  return m;
}

namespace {
void check_inputs(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b) {
  if (a.size() != b.size())
    throw Error("alignment: " + std::to_string(a.size()) + " estimated points but " + std::to_string(b.size()) +
                " reference points");
  if (a.empty()) throw Error("alignment: no points to align");
}
}  // namespace

Similarity3 umeyama(std::span<const Eigen::Vector3d> src, std::span<const Eigen::Vector3d> dst, bool with_scale) {
  check_inputs(src, dst);
  const double n = static_cast<double>(src.size());
  Eigen::Vector3d mx = Eigen::Vector3d::Zero(), my = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) mx += src[i], my += dst[i];
  mx /= n;
  my /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double var_x = 0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    cov += (dst[i] - my) * (src[i] - mx).transpose();
    var_x += (src[i] - mx).squaredNorm();
  }
  cov /= n;
  var_x /= n;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d S(1, 1, 1);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) S(2) = -1;
  Similarity3 out;
  out.R = svd.matrixU() * S.asDiagonal() * svd.matrixV().transpose();
  if (with_scale) {
    if (!(var_x > 1e-300)) throw Error("alignment: all estimated points coincide, Sim(3) scale is undefined");
    out.scale = svd.singularValues().dot(S) / var_x;
  }
  out.t = my - out.scale * out.R * mx;
  return out;
}

Similarity3 align_points(std::span<const Eigen::Vector3d> est, std::span<const Eigen::Vector3d> gt, AlignMode mode) {
  check_inputs(est, gt);
  if (mode == AlignMode::kNone) return {};
  return umeyama(est, gt, mode == AlignMode::kSim3);
}

}  // namespace prism3d::eval
