#pragma once
// Per-Gaussian projection, spherical harmonics and their VJPs (docs/method.md#rasterizer),
// templated on the scalar so the double reference and the float fast rasterizer share one
// finite-difference-tested formula set. Pixel-level compositing lives in each rasterizer.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/render/compositing_constants.hpp"
#include "core/render/gaussians.hpp"
#include "core/render/sh_constants.hpp"

namespace prism3d::render::splat {

// Classic 3DGS lambda_max floor (gsplat 1.x uses 0.01): r = ceil(3 sqrt(lambda_max)).
inline constexpr double kLambdaFloor = 0.1;

inline int sh_coeffs(int degree) { return (degree + 1) * (degree + 1); }

template <class T>
using M3 = Eigen::Matrix<T, 3, 3>;
template <class T>
using V3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using M2 = Eigen::Matrix<T, 2, 2>;
template <class T>
using M23 = Eigen::Matrix<T, 2, 3>;

// The camera in the scalar of the computation.
template <class T>
struct Cam {
  M3<T> R;
  V3<T> t;
  V3<T> center;
  T fx, fy, cx, cy;
  int width, height;
};

template <class T, class C>
Cam<T> cast_camera(const C& c) {
  Cam<T> k;
  k.R = c.R.template cast<T>();
  k.t = c.t.template cast<T>();
  k.center = (-(c.R.transpose() * c.t)).template cast<T>();
  k.fx = T(c.fx), k.fy = T(c.fy), k.cx = T(c.cx), k.cy = T(c.cy);
  k.width = c.width, k.height = c.height;
  return k;
}

template <class T>
M3<T> quat_to_rot(T w, T x, T y, T z) {
  M3<T> r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
  return r;
}

// Everything of one Gaussian in one camera that compositing and the VJP need.
template <class T>
struct Projection {
  bool visible = false;
  V3<T> p;        // camera-space mean
  M3<T> rot;      // world rotation of the Gaussian (normalised quaternion)
  V3<T> scale;    // exp(log_scale)
  M3<T> cov_cam;  // Sigma_c
  M23<T> J;       // perspective Jacobian (FoV clamped)
  bool clamp_x = false, clamp_y = false;
  T tx, ty;     // FoV-clamped x, y used in J
  M2<T> cov2d;  // J Sigma_c J^T + eps2d I
  T mean2d[2];
  T conic[3];                    // (a, b, c) of cov2d^-1
  T opacity;                     // sigmoid(logit)
  T radius;                      // pixels (integer valued)
  int tile_min[2], tile_max[2];  // [min, max) tile rectangle
};

template <class T>
T sigmoid(T x) {
  return T(1) / (T(1) + std::exp(-x));
}

// Limits of x/z and y/z used in the perspective Jacobian (the image plus 30 % of its half-width
// each side; docs/method.md#projection): xp/xn right/left, yp/yn down/up, all positive.
template <class T>
struct FovLimits {
  T xp, xn, yp, yn;
};
template <class T>
FovLimits<T> fov_limits(const Cam<T>& cam) {
  const T tan_fx = T(0.5) * cam.width / cam.fx, tan_fy = T(0.5) * cam.height / cam.fy;
  return {(cam.width - cam.cx) / cam.fx + T(0.3) * tan_fx, cam.cx / cam.fx + T(0.3) * tan_fx,
          (cam.height - cam.cy) / cam.fy + T(0.3) * tan_fy, cam.cy / cam.fy + T(0.3) * tan_fy};
}

// The [min, max) tile rectangle of a splat at (mx, my) with radius r (docs/method.md#tile-binning), clamped to
// the image's tiles; empty when min >= max on either axis.
template <class T>
void tile_rect(T mx, T my, T r, int width, int height, int tile_min[2], int tile_max[2]) {
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  tile_min[0] = std::clamp(int(std::floor((mx - r) / kTile)), 0, tiles_x);
  tile_max[0] = std::clamp(int(std::ceil((mx + r) / kTile)), 0, tiles_x);
  tile_min[1] = std::clamp(int(std::floor((my - r) / kTile)), 0, tiles_y);
  tile_max[1] = std::clamp(int(std::ceil((my + r) / kTile)), 0, tiles_y);
}

// Projection and culling of Gaussian i (docs/method.md#projection, tile rectangle: #tile-binning).
template <class T>
Projection<T> project(const Gaussians& g, std::size_t i, const Cam<T>& cam, T near_plane, T far_plane, T eps2d) {
  Projection<T> pr;
  const float* m = &g.means[3 * i];
  const V3<T> mu(static_cast<T>(m[0]), static_cast<T>(m[1]), static_cast<T>(m[2]));
  pr.p = cam.R * mu + cam.t;
  const T z = pr.p.z();
  if (!(z >= near_plane) || z > far_plane) return pr;
  const float* q = &g.quats[4 * i];
  T qw = q[0], qx = q[1], qy = q[2], qz = q[3];
  const T qn = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
  if (!(qn > T(0))) return pr;
  qw /= qn, qx /= qn, qy /= qn, qz /= qn;
  pr.rot = quat_to_rot(qw, qx, qy, qz);
  const float* ls = &g.log_scales[3 * i];
  pr.scale = V3<T>(std::exp(T(ls[0])), std::exp(T(ls[1])), std::exp(T(ls[2])));
  const M3<T> rc = cam.R * pr.rot * pr.scale.asDiagonal();  // Sigma_c = rc rc^T
  pr.cov_cam = rc * rc.transpose();

  const FovLimits<T> lim = fov_limits(cam);
  const T lim_xp = lim.xp, lim_xn = lim.xn, lim_yp = lim.yp, lim_yn = lim.yn;
  const T xz = pr.p.x() / z, yz = pr.p.y() / z;
  pr.clamp_x = xz < -lim_xn || xz > lim_xp;
  pr.clamp_y = yz < -lim_yn || yz > lim_yp;
  const T tx = z * std::clamp(xz, -lim_xn, lim_xp);
  const T ty = z * std::clamp(yz, -lim_yn, lim_yp);
  pr.tx = tx, pr.ty = ty;
  pr.J << cam.fx / z, 0, -cam.fx * tx / (z * z), 0, cam.fy / z, -cam.fy * ty / (z * z);
  const M23<T> jr = pr.J * rc;
  pr.cov2d = jr * jr.transpose();
  pr.cov2d(0, 0) += eps2d;
  pr.cov2d(1, 1) += eps2d;
  const T det = pr.cov2d(0, 0) * pr.cov2d(1, 1) - pr.cov2d(0, 1) * pr.cov2d(0, 1);
  if (!(det > T(0))) return pr;
  pr.conic[0] = pr.cov2d(1, 1) / det;
  pr.conic[1] = -pr.cov2d(0, 1) / det;
  pr.conic[2] = pr.cov2d(0, 0) / det;
  const T half_tr = T(0.5) * (pr.cov2d(0, 0) + pr.cov2d(1, 1));
  const T lambda = half_tr + std::sqrt(std::max(T(kLambdaFloor), half_tr * half_tr - det));
  pr.radius = std::ceil(T(3) * std::sqrt(lambda));
  pr.mean2d[0] = cam.fx * xz + cam.cx;
  pr.mean2d[1] = cam.fy * yz + cam.cy;
  const T mx = pr.mean2d[0], my = pr.mean2d[1], r = pr.radius;
  if (!(r > 0) || mx + r <= 0 || mx - r >= cam.width || my + r <= 0 || my - r >= cam.height) return pr;
  tile_rect(mx, my, r, cam.width, cam.height, pr.tile_min, pr.tile_max);
  if (pr.tile_min[0] >= pr.tile_max[0] || pr.tile_min[1] >= pr.tile_max[1]) return pr;
  pr.opacity = sigmoid(T(g.opacity_logits[i]));
  pr.visible = true;
  return pr;
}

// SH basis Y_k(d) for k < 16 and, when grad is non-null, dY_k/d(x,y,z) of the polynomial.
template <class T>
void sh_basis(int degree, const V3<T>& d, T* y, V3<T>* grad) {
  const T x = d.x(), yy_ = d.y(), z = d.z();
  const T& Y = yy_;
  y[0] = T(kC0);
  if (grad) grad[0].setZero();
  if (degree < 1) return;
  y[1] = T(-kC1) * Y, y[2] = T(kC1) * z, y[3] = T(-kC1) * x;
  if (grad) {
    grad[1] = V3<T>(0, T(-kC1), 0), grad[2] = V3<T>(0, 0, T(kC1)), grad[3] = V3<T>(T(-kC1), 0, 0);
  }
  if (degree < 2) return;
  const T xx = x * x, yy = Y * Y, zz = z * z, xy = x * Y, yz = Y * z, xz = x * z;
  y[4] = T(kC2[0]) * xy;
  y[5] = T(kC2[1]) * yz;
  y[6] = T(kC2[2]) * (2 * zz - xx - yy);
  y[7] = T(kC2[3]) * xz;
  y[8] = T(kC2[4]) * (xx - yy);
  if (grad) {
    grad[4] = T(kC2[0]) * V3<T>(Y, x, 0);
    grad[5] = T(kC2[1]) * V3<T>(0, z, Y);
    grad[6] = T(kC2[2]) * V3<T>(-2 * x, -2 * Y, 4 * z);
    grad[7] = T(kC2[3]) * V3<T>(z, 0, x);
    grad[8] = T(kC2[4]) * V3<T>(2 * x, -2 * Y, 0);
  }
  if (degree < 3) return;
  y[9] = T(kC3[0]) * Y * (3 * xx - yy);
  y[10] = T(kC3[1]) * xy * z;
  y[11] = T(kC3[2]) * Y * (4 * zz - xx - yy);
  y[12] = T(kC3[3]) * z * (2 * zz - 3 * xx - 3 * yy);
  y[13] = T(kC3[4]) * x * (4 * zz - xx - yy);
  y[14] = T(kC3[5]) * z * (xx - yy);
  y[15] = T(kC3[6]) * x * (xx - 3 * yy);
  if (grad) {
    grad[9] = T(kC3[0]) * V3<T>(6 * xy, 3 * xx - 3 * yy, 0);
    grad[10] = T(kC3[1]) * V3<T>(yz, xz, xy);
    grad[11] = T(kC3[2]) * V3<T>(-2 * xy, 4 * zz - xx - 3 * yy, 8 * yz);
    grad[12] = T(kC3[3]) * V3<T>(-6 * xz, -6 * yz, 6 * zz - 3 * xx - 3 * yy);
    grad[13] = T(kC3[4]) * V3<T>(4 * zz - 3 * xx - yy, -2 * xy, 8 * xz);
    grad[14] = T(kC3[5]) * V3<T>(2 * xz, -2 * yz, xx - yy);
    grad[15] = T(kC3[6]) * V3<T>(3 * xx - 3 * yy, -6 * xy, 0);
  }
}

// Colour before the clamp: sum_k f_k Y_k(d) + 0.5, d = normalize(mu - c).
template <class T>
V3<T> sh_color_raw(const Gaussians& g, std::size_t i, int degree, const V3<T>& cam_center) {
  const float* m = &g.means[3 * i];
  V3<T> dir = V3<T>(static_cast<T>(m[0]), static_cast<T>(m[1]), static_cast<T>(m[2])) - cam_center;
  const T n = dir.norm();
  const V3<T> d = n > T(0) ? V3<T>(dir / n) : V3<T>(0, 0, 1);
  T y[16];
  sh_basis<T>(degree, d, y, nullptr);
  const float* f0 = &g.sh0[3 * i];
  const float* fr = &g.sh_rest[std::size_t(kShRestCoeffs) * 3 * i];
  V3<T> c(T(f0[0]) * y[0], T(f0[1]) * y[0], T(f0[2]) * y[0]);
  for (int k = 1; k < sh_coeffs(degree); ++k)
    for (int ch = 0; ch < 3; ++ch) c[ch] += T(fr[3 * (k - 1) + ch]) * y[k];
  return c + V3<T>::Constant(T(0.5));
}

// 2-D gradients of one Gaussian accumulated by compositing.
template <class T>
struct ScreenGrad {
  T mean2d[2] = {0, 0};
  T conic[3] = {0, 0, 0};
  T opacity = 0;
  T color[3] = {0, 0, 0};  // d/d(clamped colour)
  T depth = 0;             // d/d(p.z) through the rendered depth
};

// Adds the parameter gradients of Gaussian i to `grads` and returns its 6-vector pose gradient
// (left perturbation V <- Exp(delta) V, delta = (rho, phi), docs/method.md#pose-gradients: mean, covariance and SH
// view-direction paths). positive_mask: bit ch set when the raw colour channel ch was > 0 in
// forward (the clamp), or -1 to recompute it here.
template <class T>
Eigen::Matrix<T, 6, 1> projection_backward(const Gaussians& g, std::size_t i, const Cam<T>& cam,
                                           const Projection<T>& pr, int degree, const ScreenGrad<T>& sg,
                                           GaussianGrads& grads, int positive_mask = -1) {
  // Colour -> SH coefficients and view direction.
  const float* m = &g.means[3 * i];
  const V3<T> mu(static_cast<T>(m[0]), static_cast<T>(m[1]), static_cast<T>(m[2]));
  const V3<T> dir = mu - cam.center;
  const T n = dir.norm();
  const V3<T> d = n > T(0) ? V3<T>(dir / n) : V3<T>(0, 0, 1);
  if (positive_mask < 0) {
    const V3<T> raw = sh_color_raw<T>(g, i, degree, cam.center);
    positive_mask = (raw[0] > T(0) ? 1 : 0) | (raw[1] > T(0) ? 2 : 0) | (raw[2] > T(0) ? 4 : 0);
  }
  V3<T> gcol;
  for (int ch = 0; ch < 3; ++ch) gcol[ch] = (positive_mask >> ch) & 1 ? sg.color[ch] : T(0);
  T y[16];
  V3<T> dy[16];
  sh_basis<T>(degree, d, y, dy);
  const float* fr = &g.sh_rest[std::size_t(kShRestCoeffs) * 3 * i];
  float* gf0 = &grads.sh0[3 * i];
  float* gfr = &grads.sh_rest[std::size_t(kShRestCoeffs) * 3 * i];
  for (int ch = 0; ch < 3; ++ch) gf0[ch] += float(y[0] * gcol[ch]);
  V3<T> g_d = V3<T>::Zero();
  for (int k = 1; k < sh_coeffs(degree); ++k) {
    T dot = 0;
    for (int ch = 0; ch < 3; ++ch) {
      gfr[3 * (k - 1) + ch] += float(y[k] * gcol[ch]);
      dot += T(fr[3 * (k - 1) + ch]) * gcol[ch];
    }
    g_d += dot * dy[k];
  }
  V3<T> g_dir = V3<T>::Zero();
  if (n > T(0)) g_dir = (g_d - g_d.dot(d) * d) / n;

  // Conic -> 2-D covariance -> camera covariance and Jacobian.
  M2<T> Q;
  Q << pr.conic[0], pr.conic[1], pr.conic[1], pr.conic[2];
  M2<T> GQ;
  GQ << sg.conic[0], T(0.5) * sg.conic[1], T(0.5) * sg.conic[1], sg.conic[2];
  const M2<T> G2 = -Q * GQ * Q;
  const M3<T> Gc = pr.J.transpose() * G2 * pr.J;
  const M23<T> GJ = T(2) * G2 * pr.J * pr.cov_cam;

  const T x = pr.p.x(), yv = pr.p.y(), z = pr.p.z();
  const T fx = cam.fx, fy = cam.fy;
  V3<T> gp(fx / z * sg.mean2d[0], fy / z * sg.mean2d[1], -(fx * x * sg.mean2d[0] + fy * yv * sg.mean2d[1]) / (z * z));
  const T tx = pr.tx, ty = pr.ty;
  const T z2 = z * z, z3 = z2 * z;
  if (!pr.clamp_x)
    gp.x() += -fx / z2 * GJ(0, 2);
  else
    gp.z() += -fx * tx / z3 * GJ(0, 2);
  if (!pr.clamp_y)
    gp.y() += -fy / z2 * GJ(1, 2);
  else
    gp.z() += -fy * ty / z3 * GJ(1, 2);
  gp.z() += -fx / z2 * GJ(0, 0) - fy / z2 * GJ(1, 1) + 2 * fx * tx / z3 * GJ(0, 2) + 2 * fy * ty / z3 * GJ(1, 2);
  gp.z() += sg.depth;

  // World-space mean and covariance.
  const V3<T> g_mu = cam.R.transpose() * gp + g_dir;
  const M3<T> Gw = cam.R.transpose() * Gc * cam.R;
  const M3<T> Mrs = pr.rot * pr.scale.asDiagonal();
  const M3<T> gM = (Gw + Gw.transpose()) * Mrs;
  M3<T> gR = gM * pr.scale.asDiagonal();
  float* gm = &grads.means[3 * i];
  for (int k = 0; k < 3; ++k) gm[k] += float(g_mu[k]);
  float* gls = &grads.log_scales[3 * i];
  for (int k = 0; k < 3; ++k) gls[k] += float(pr.rot.col(k).dot(gM.col(k)) * pr.scale[k]);
  const float* q = &g.quats[4 * i];
  T qw = q[0], qx = q[1], qy = q[2], qz = q[3];
  const T qn = std::sqrt(qw * qw + qx * qx + qy * qy + qz * qz);
  qw /= qn, qx /= qn, qy /= qn, qz /= qn;
  const M3<T>& G = gR;
  Eigen::Matrix<T, 4, 1> vq;
  vq[0] = 2 * (qx * (G(2, 1) - G(1, 2)) + qy * (G(0, 2) - G(2, 0)) + qz * (G(1, 0) - G(0, 1)));
  vq[1] = 2 * (-2 * qx * (G(1, 1) + G(2, 2)) + qy * (G(1, 0) + G(0, 1)) + qz * (G(2, 0) + G(0, 2)) +
               qw * (G(2, 1) - G(1, 2)));
  vq[2] = 2 * (qx * (G(1, 0) + G(0, 1)) - 2 * qy * (G(0, 0) + G(2, 2)) + qz * (G(2, 1) + G(1, 2)) +
               qw * (G(0, 2) - G(2, 0)));
  vq[3] = 2 * (qx * (G(2, 0) + G(0, 2)) + qy * (G(2, 1) + G(1, 2)) - 2 * qz * (G(0, 0) + G(1, 1)) +
               qw * (G(1, 0) - G(0, 1)));
  const Eigen::Matrix<T, 4, 1> qh(qw, qx, qy, qz);
  const Eigen::Matrix<T, 4, 1> gq = (vq - vq.dot(qh) * qh) / qn;
  float* gqo = &grads.quats[4 * i];
  for (int k = 0; k < 4; ++k) gqo[k] += float(gq[k]);
  grads.opacity_logits[i] += float(sg.opacity * pr.opacity * (T(1) - pr.opacity));

  // Pose: rho = sum dL/dp + R dL/ddir; phi = p x dL/dp + vee(B - B^T), B = Gc Sc - Sc Gc.
  Eigen::Matrix<T, 6, 1> dpose;
  dpose.template head<3>() = gp + cam.R * g_dir;
  const M3<T> B = Gc * pr.cov_cam - pr.cov_cam * Gc;
  const M3<T> A = B - B.transpose();
  dpose.template tail<3>() = pr.p.cross(gp) + V3<T>(A(2, 1), A(0, 2), A(1, 0));
  return dpose;
}

}  // namespace prism3d::render::splat
