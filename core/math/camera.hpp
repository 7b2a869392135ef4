#pragma once
// Projection and unprojection for every COLMAP camera model (formulas as COLMAP defines them):
// camera-frame point → pixel (with distortion), and pixel → ray by iterative undistortion.
// Pixels follow COLMAP: the top-left pixel's centre is (0.5, 0.5). The distortion templates work
// on double and ceres::Jet, so bundle adjustment can use them directly.
#include <Eigen/Core>
#include <cmath>
#include <string_view>

#include "core/math/camera_models.hpp"

namespace prism3d::math {

template <class S>
using Vec2 = Eigen::Matrix<S, 2, 1>;

// Throws prism3d::Error unless params has the model's count, all finite, with positive focal(s).
void validate_intrinsics(const CameraIntrinsics& cam);
// COLMAP's parameter list of a model, e.g. "fx, fy, cx, cy, k1, k2, p1, p2".
std::string_view camera_param_names(CameraModel model);

// Models whose first parameters are (f, cx, cy) rather than (fx, fy, cx, cy).
constexpr bool has_single_focal(CameraModel m) {
  return m == CameraModel::kSimplePinhole || m == CameraModel::kSimpleRadial || m == CameraModel::kRadial ||
         m == CameraModel::kSimpleRadialFisheye || m == CameraModel::kRadialFisheye;
}
// Models that first map the normalised point to equidistant fisheye coordinates θ·(u,v)/r.
constexpr bool is_fisheye(CameraModel m) {
  return m == CameraModel::kOpenCVFisheye || m == CameraModel::kSimpleRadialFisheye ||
         m == CameraModel::kRadialFisheye || m == CameraModel::kThinPrismFisheye;
}
constexpr int extra_params_offset(CameraModel m) { return has_single_focal(m) ? 3 : 4; }

// Radial k1..k4, tangential p1,p2 and thin-prism sx1,sy1 of a fisheye model in a common layout.
template <class S>
struct FisheyeCoeffs {
  S k[4] = {S(0), S(0), S(0), S(0)};
  S p1 = S(0), p2 = S(0), sx1 = S(0), sy1 = S(0);
};
template <class S>
FisheyeCoeffs<S> fisheye_coeffs(CameraModel m, const S* e) {
  FisheyeCoeffs<S> c;
  switch (m) {
    case CameraModel::kSimpleRadialFisheye: c.k[0] = e[0]; break;
    case CameraModel::kRadialFisheye: c.k[0] = e[0], c.k[1] = e[1]; break;
    case CameraModel::kOpenCVFisheye: c.k[0] = e[0], c.k[1] = e[1], c.k[2] = e[2], c.k[3] = e[3]; break;
    case CameraModel::kThinPrismFisheye:  // k1, k2, p1, p2, k3, k4, sx1, sy1
      c.k[0] = e[0], c.k[1] = e[1], c.p1 = e[2], c.p2 = e[3], c.k[2] = e[4], c.k[3] = e[5], c.sx1 = e[6], c.sy1 = e[7];
      break;
    default: break;
  }
  return c;
}

// Distortion of fisheye models applied to equidistant coordinates x_e (|x_e| = θ).
template <class S>
Vec2<S> fisheye_distort_equidistant(const FisheyeCoeffs<S>& c, const Vec2<S>& xe) {
  const S u2 = xe(0) * xe(0), v2 = xe(1) * xe(1), uv = xe(0) * xe(1), r2 = u2 + v2;
  const S radial = r2 * (c.k[0] + r2 * (c.k[1] + r2 * (c.k[2] + r2 * c.k[3])));
  return Vec2<S>(xe(0) + xe(0) * radial + S(2) * c.p1 * uv + c.p2 * (r2 + S(2) * u2) + c.sx1 * r2,
                 xe(1) + xe(1) * radial + S(2) * c.p2 * uv + c.p1 * (r2 + S(2) * v2) + c.sy1 * r2);
}

// Normalised image point (u, v) = (X/Z, Y/Z) → equidistant coordinates θ·(u,v)/r, θ = atan(r).
template <class S>
Vec2<S> to_equidistant(const Vec2<S>& uv) {
  using std::atan;
  using std::sqrt;
  const S r2 = uv.squaredNorm();
  if (r2 < S(1e-10)) return uv * (S(1) - r2 / S(3));  // atan(r)/r series, exact to r⁴
  const S r = sqrt(r2);
  return uv * (atan(r) / r);
}

// Devernay–Faugeras FOV distortion factor r_d/r_u = atan(2 r tan(ω/2)) / (r ω), with series for
// small ω or r (COLMAP's thresholds 1e-4 on ω² and r²). COLMAP's small-ω branch reuses the
// expansion of the inverse map; this uses the forward map's own (1 + ω²/12 − r²ω²/3 + O(ω⁴)),
// and both series carry one order more than COLMAP's so the seams are continuous to ~1e-12.
template <class S>
S fov_distort_factor(const S& omega, const S& r2) {
  using std::atan;
  using std::sqrt;
  using std::tan;
  const S w2 = omega * omega;
  if (w2 < S(1e-4)) return S(1) + w2 / S(12) - r2 * w2 / S(3) + w2 * w2 * (S(1.0 / 120) - r2 / S(12) + r2 * r2 / S(5));
  const S th = tan(omega / S(2));
  if (r2 < S(1e-4)) {
    const S x2 = S(4) * r2 * th * th;  // atan(x)/x = 1 − x²/3 + x⁴/5
    return S(2) * th / omega * (S(1) - x2 / S(3) + x2 * x2 / S(5));
  }
  const S r = sqrt(r2);
  return atan(r * S(2) * th) / (r * omega);
}
// Its inverse r_u/r_d = tan(r ω) / (2 r tan(ω/2)).
template <class S>
S fov_undistort_factor(const S& omega, const S& r2) {
  using std::sqrt;
  using std::tan;
  const S w2 = omega * omega;
  if (w2 < S(1e-4))
    return S(1) - w2 / S(12) + r2 * w2 / S(3) + w2 * w2 * (S(-1.0 / 720) - r2 / S(36) + S(2) * r2 * r2 / S(15));
  if (r2 < S(1e-4)) {
    const S y2 = r2 * w2;  // tan(y)/y = 1 + y²/3 + 2y⁴/15
    return omega / (S(2) * tan(omega / S(2))) * (S(1) + y2 / S(3) + S(2) * y2 * y2 / S(15));
  }
  const S r = sqrt(r2);
  return tan(r * omega) / (r * S(2) * tan(omega / S(2)));
}

// Normalised point (X/Z, Y/Z) → distorted normalised point (before focal and principal point).
template <class S>
Vec2<S> distort_normalized(CameraModel m, const S* extra, const Vec2<S>& uv) {
  const S u = uv(0), v = uv(1);
  const S u2 = u * u, v2 = v * v, uvp = u * v, r2 = u2 + v2;
  switch (m) {
    case CameraModel::kSimplePinhole:
    case CameraModel::kPinhole: return uv;
    case CameraModel::kSimpleRadial: return uv * (S(1) + extra[0] * r2);
    case CameraModel::kRadial: return uv * (S(1) + r2 * (extra[0] + extra[1] * r2));
    case CameraModel::kOpenCV: {
      const S k1 = extra[0], k2 = extra[1], p1 = extra[2], p2 = extra[3];
      const S radial = S(1) + r2 * (k1 + k2 * r2);
      return Vec2<S>(u * radial + S(2) * p1 * uvp + p2 * (r2 + S(2) * u2),
                     v * radial + S(2) * p2 * uvp + p1 * (r2 + S(2) * v2));
    }
    case CameraModel::kFullOpenCV: {
      const S k1 = extra[0], k2 = extra[1], p1 = extra[2], p2 = extra[3], k3 = extra[4], k4 = extra[5], k5 = extra[6],
              k6 = extra[7];
      const S radial = (S(1) + r2 * (k1 + r2 * (k2 + r2 * k3))) / (S(1) + r2 * (k4 + r2 * (k5 + r2 * k6)));
      return Vec2<S>(u * radial + S(2) * p1 * uvp + p2 * (r2 + S(2) * u2),
                     v * radial + S(2) * p2 * uvp + p1 * (r2 + S(2) * v2));
    }
    case CameraModel::kFOV: return uv * fov_distort_factor<S>(extra[0], r2);
    case CameraModel::kOpenCVFisheye:
    case CameraModel::kSimpleRadialFisheye:
    case CameraModel::kRadialFisheye:
    case CameraModel::kThinPrismFisheye:
      return fisheye_distort_equidistant<S>(fisheye_coeffs<S>(m, extra), to_equidistant<S>(uv));
  }
  return uv;
}

// Camera-frame point → pixel. params in COLMAP order for `m`; the point must have Z > 0.
template <class S>
Vec2<S> project_point(CameraModel m, const S* params, const Eigen::Matrix<S, 3, 1>& p) {
  const Vec2<S> uv(p(0) / p(2), p(1) / p(2));
  const Vec2<S> d = distort_normalized<S>(m, params + extra_params_offset(m), uv);
  if (has_single_focal(m)) return Vec2<S>(params[0] * d(0) + params[1], params[0] * d(1) + params[2]);
  return Vec2<S>(params[0] * d(0) + params[2], params[1] * d(1) + params[3]);
}

// Non-template entry points (checked: they validate the intrinsics first).
Eigen::Vector2d project(const CameraIntrinsics& cam, const Eigen::Vector3d& p_cam);
// Normalised point (X/Z, Y/Z) → pixel.
Eigen::Vector2d project_normalized(const CameraIntrinsics& cam, const Eigen::Vector2d& uv);
// Pixel → ray in the camera frame: (u, v, 1) with (u, v) the undistorted normalised point,
// solved to |distort(u,v) − target| < 1e-12 (Newton; FOV in closed form). Fisheye pixels that
// look 90° or more off-axis have no z = 1 point: they get the unit direction instead (z ≤ 0).
Eigen::Vector3d unproject(const CameraIntrinsics& cam, const Eigen::Vector2d& pixel);

}  // namespace prism3d::math
