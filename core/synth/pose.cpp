#include "core/synth/pose.hpp"

#include <cmath>

namespace prism3d::synth {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

Eigen::Isometry3d se3_exp(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>(), phi = xi.tail<3>();
  const double th = phi.norm();
  const Eigen::Matrix3d W = skew(phi), W2 = W * W;
  double a, b, c;  // sin/th, (1-cos)/th², (th-sin)/th³
  if (th < 1e-5) {
    a = 1 - th * th / 6;
    b = 0.5 - th * th / 24;
    c = 1.0 / 6 - th * th / 120;
  } else {
    a = std::sin(th) / th;
    b = (1 - std::cos(th)) / (th * th);
    c = (th - std::sin(th)) / (th * th * th);
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Matrix3d::Identity() + a * W + b * W2;
  T.translation() = (Eigen::Matrix3d::Identity() + b * W + c * W2) * rho;
  return T;
}

Vector6d se3_log(const Eigen::Isometry3d& T) {
  const Eigen::AngleAxisd aa(T.linear());
  const Eigen::Vector3d phi = aa.axis() * aa.angle();
  const double th = aa.angle();
  const Eigen::Matrix3d W = skew(phi), W2 = W * W;
  double k;  // (1/th²)(1 - th sin/(2(1-cos)))
  if (th < 1e-5)
    k = 1.0 / 12 + th * th / 720;
  else
    k = (1 - th * std::sin(th) / (2 * (1 - std::cos(th)))) / (th * th);
  const Eigen::Matrix3d Jinv = Eigen::Matrix3d::Identity() - 0.5 * W + k * W2;
  Vector6d xi;
  xi.head<3>() = Jinv * T.translation();
  xi.tail<3>() = phi;
  return xi;
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  return a * se3_exp(s * se3_log(a.inverse() * b));
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                          const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up);
  if (x.norm() < 1e-9) x = z.unitOrthogonal();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

Intrinsics intrinsics_from_hfov(int width, int height, double hfov_deg) {
  Intrinsics K;
  K.width = width;
  K.height = height;
  K.fx = K.fy = 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0);
  K.cx = 0.5 * width;
  K.cy = 0.5 * height;
  return K;
}

render::Camera make_camera(const Intrinsics& K, const Eigen::Isometry3d& c2w) {
  render::Camera cam;
  cam.width = K.width;
  cam.height = K.height;
  cam.fx = K.fx;
  cam.fy = K.fy;
  cam.cx = K.cx;
  cam.cy = K.cy;
  cam.R = c2w.linear().transpose();
  cam.t = -cam.R * c2w.translation();
  return cam;
}

}  // namespace prism3d::synth
