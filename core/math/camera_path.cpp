#include "core/math/camera_path.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/math/so3.hpp"

namespace prism3d::math {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t k = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

Eigen::Vector3d centre_of(const Eigen::Matrix4d& T) { return T.block<3, 1>(0, 3); }

// Centripetal Catmull-Rom (Barry-Goldman) between p1 and p2 at u in [0,1].
Eigen::Vector3d catmull_rom_centripetal(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                                        const Eigen::Vector3d& p3, double u, double eps) {
  const double t0 = 0;
  const double t1 = t0 + std::sqrt((p1 - p0).norm()) + eps;
  const double t2 = t1 + std::sqrt((p2 - p1).norm()) + eps;
  const double t3 = t2 + std::sqrt((p3 - p2).norm()) + eps;
  const double t = t1 + u * (t2 - t1);
  const Eigen::Vector3d a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0);
  const Eigen::Vector3d a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1);
  const Eigen::Vector3d a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2);
  const Eigen::Vector3d b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0);
  const Eigen::Vector3d b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
  return ((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1);
}

// Uniform Catmull-Rom between w1 and w2 at u.
Eigen::Vector3d catmull_rom_uniform(const Eigen::Vector3d& w0, const Eigen::Vector3d& w1, const Eigen::Vector3d& w2,
                                    const Eigen::Vector3d& w3, double u) {
  return 0.5 *
         (2 * w1 + (w2 - w0) * u + (2 * w0 - 5 * w1 + 4 * w2 - w3) * u * u + (3 * w1 - w0 - 3 * w2 + w3) * u * u * u);
}

// 2-D convex hull, counter-clockwise (Andrew's monotone chain); collinear points dropped.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Distance from the origin to the nearest edge of a counter-clockwise hull; negative when the
// origin is outside it, 0 for a degenerate hull.
double hull_inradius(const std::vector<Eigen::Vector2d>& h) {
  if (h.size() < 3) return 0;
  double r = 1e300;
  for (size_t i = 0; i < h.size(); ++i) {
    const Eigen::Vector2d a = h[i], b = h[(i + 1) % h.size()], e = b - a;
    r = std::min(r, (e.x() * (-a.y()) - e.y() * (-a.x())) / e.norm());
  }
  return r;
}

}  // namespace

Eigen::Matrix4d look_at_pose(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  Eigen::Vector3d z = target - eye;
  z = z.norm() > 0 ? z.normalized() : Eigen::Vector3d::UnitZ();
  Eigen::Vector3d x = (-up).cross(z);
  x = x.norm() > 1e-9 ? x.normalized() : z.unitOrthogonal();
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<3, 1>(0, 0) = x;
  T.block<3, 1>(0, 1) = z.cross(x);
  T.block<3, 1>(0, 2) = z;
  T.block<3, 1>(0, 3) = eye;
  return T;
}

CameraRig analyse_cameras(std::span<const Eigen::Matrix4d> T_wc, std::span<const float> points_xyz) {
  if (T_wc.empty()) throw Error("camera path: no cameras");
  const size_t n = T_wc.size();
  CameraRig rig;
  Eigen::Vector3d up = Eigen::Vector3d::Zero(), fwd = Eigen::Vector3d::Zero(), mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& T : T_wc) {
    const Eigen::Vector3d f = T.block<3, 1>(0, 2).normalized(), c = centre_of(T);
    up -= T.block<3, 1>(0, 1).normalized();
    fwd += f;
    mean += c;
    // Least squares of the distances to every optical axis: sum (I - f f^T)(p - c) = 0.
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - f * f.transpose();
    A += P;
    b += P * c;
  }
  rig.up = up.norm() > 1e-9 ? up.normalized() : -Eigen::Vector3d::UnitY();
  rig.forward = fwd.norm() > 1e-9 ? fwd.normalized() : T_wc[0].block<3, 1>(0, 2).normalized();
  rig.camera_centroid = mean / double(n);
  double min_cos = 1;
  for (const auto& T : T_wc) min_cos = std::min(min_cos, T.block<3, 1>(0, 2).normalized().dot(rig.forward));
  const size_t m = points_xyz.size() / 3;
  auto point = [&](size_t i) {
    return Eigen::Vector3d(points_xyz[3 * i], points_xyz[3 * i + 1], points_xyz[3 * i + 2]);
  };
  // Axes that all but meet (not near-parallel): the point closest to them. Otherwise (a forward
  // rig, one camera) the median depth of the scene ahead of the cameras.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  bool have_centre = eig.eigenvalues()[0] > 0.02 * double(n);
  if (have_centre) {
    rig.centre = A.ldlt().solve(b);
    have_centre = (rig.centre - rig.camera_centroid).dot(rig.forward) > 0 || min_cos < 0.5;
  }
  if (!have_centre) {
    std::vector<double> depth;
    for (size_t i = 0; i < m; ++i) {
      const double d = (point(i) - rig.camera_centroid).dot(rig.forward);
      if (d > 0) depth.push_back(d);
    }
    double spread = 0;
    for (const auto& T : T_wc) spread = std::max(spread, (centre_of(T) - rig.camera_centroid).norm());
    const double d = depth.empty() ? std::max(1.0, 4 * spread) : median(depth);
    rig.centre = rig.camera_centroid + d * rig.forward;
  }
  std::vector<double> cam_dist, point_dist;
  for (const auto& T : T_wc) cam_dist.push_back((centre_of(T) - rig.centre).norm());
  for (size_t i = 0; i < m; ++i) point_dist.push_back((point(i) - rig.centre).norm());
  rig.camera_radius = median(cam_dist);
  rig.scene_radius = m ? median(point_dist) : rig.camera_radius;
  if (n >= 2 && min_cos > std::cos(35.0 * M_PI / 180.0))
    rig.layout = CameraLayout::kForward;
  else
    rig.layout = m && rig.scene_radius > rig.camera_radius ? CameraLayout::kInside : CameraLayout::kOutside;
  return rig;
}

std::vector<Eigen::Matrix4d> interpolate_poses(std::span<const Eigen::Matrix4d> keys, int frames) {
  if (keys.empty()) throw Error("camera path: no poses to interpolate");
  if (frames < 1) throw Error("camera path: frames must be >= 1");
  const int n = int(keys.size());
  if (n == 1 || frames == 1) return std::vector<Eigen::Matrix4d>(size_t(frames), keys.front());
  std::vector<Eigen::Vector3d> p(n);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) mean += (p[i] = centre_of(keys[i]));
  mean /= n;
  double extent = 0;
  for (const auto& c : p) extent = std::max(extent, (c - mean).norm());
  const double eps = 1e-9 * std::max(extent, 1e-9);
  auto R = [&](int i) -> Eigen::Matrix3d { return keys[i].topLeftCorner<3, 3>(); };
  // The pose at s in [0, n-1]: segment i = floor(s), phantom keys mirrored past both ends.
  auto pose_at = [&](double s) {
    const int i = std::clamp(int(std::floor(s)), 0, n - 2);
    const double u = std::clamp(s - i, 0.0, 1.0);
    const Eigen::Vector3d p0 = i > 0 ? p[i - 1] : 2 * p[0] - p[1];
    const Eigen::Vector3d p3 = i + 2 < n ? p[i + 2] : 2 * p[n - 1] - p[n - 2];
    const Eigen::Matrix3d Ri_t = R(i).transpose();
    const Eigen::Vector3d w2 = so3_log<double>(Eigen::Matrix3d(Ri_t * R(i + 1)));
    const Eigen::Vector3d w0 = i > 0 ? so3_log<double>(Eigen::Matrix3d(Ri_t * R(i - 1))) : Eigen::Vector3d(-w2);
    const Eigen::Vector3d w3 = i + 2 < n ? so3_log<double>(Eigen::Matrix3d(Ri_t * R(i + 2))) : Eigen::Vector3d(2 * w2);
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = R(i) * so3_exp<double>(catmull_rom_uniform(w0, Eigen::Vector3d::Zero(), w2, w3, u));
    T.block<3, 1>(0, 3) = catmull_rom_centripetal(p0, p[i], p[i + 1], p3, u, eps);
    return T;
  };
  // Constant speed: arc length of the centres plus the turned angle (one radian weighs as much as
  // moving the rig's extent), tabulated densely and inverted.
  const double rho = extent > 0 ? extent : 1.0;
  constexpr int kSteps = 32;
  std::vector<double> s_tab, len_tab;
  Eigen::Matrix4d prev = pose_at(0);
  double len = 0;
  for (int j = 0; j <= kSteps * (n - 1); ++j) {
    const double s = double(j) / kSteps;
    const Eigen::Matrix4d T = pose_at(s);
    const Eigen::Matrix3d dR = prev.topLeftCorner<3, 3>().transpose() * T.topLeftCorner<3, 3>();
    len += (centre_of(T) - centre_of(prev)).norm() + rho * so3_log<double>(dR).norm();
    s_tab.push_back(s);
    len_tab.push_back(len);
    prev = T;
  }
  std::vector<Eigen::Matrix4d> out;
  out.reserve(size_t(frames));
  for (int k = 0; k < frames; ++k) {
    double s = double(k) * (n - 1) / (frames - 1);
    if (len > 0) {
      const double want = len * k / (frames - 1);
      const size_t j = std::min<size_t>(std::lower_bound(len_tab.begin(), len_tab.end(), want) - len_tab.begin(),
                                        len_tab.size() - 1);
      if (j == 0) {
        s = 0;
      } else {
        const double a = len_tab[j - 1], b = len_tab[j];
        s = s_tab[j - 1] + (b > a ? (want - a) / (b - a) : 0.0) * (s_tab[j] - s_tab[j - 1]);
      }
    }
    out.push_back(k == 0 ? keys.front() : k == frames - 1 ? keys.back() : pose_at(s));
  }
  return out;
}

std::vector<Eigen::Matrix4d> orbit_poses(const CameraRig& rig, std::span<const Eigen::Matrix4d> T_wc, int frames) {
  if (T_wc.empty()) throw Error("camera path: no cameras to orbit");
  if (frames < 1) throw Error("camera path: frames must be >= 1");
  std::vector<Eigen::Matrix4d> out;
  out.reserve(size_t(frames));
  if (rig.layout == CameraLayout::kForward) {
    // A circle in the plane of the cameras, facing the centre ahead (the LLFF render path).
    Eigen::Vector3d a = T_wc[0].block<3, 1>(0, 0);
    a = (a - a.dot(rig.forward) * rig.forward).normalized();
    const Eigen::Vector3d b = rig.forward.cross(a);
    double spread = 0;
    for (const auto& T : T_wc) {
      const Eigen::Vector3d d = centre_of(T) - rig.camera_centroid;
      spread += (d - d.dot(rig.forward) * rig.forward).squaredNorm();
    }
    double r = std::sqrt(spread / double(T_wc.size()));
    if (r <= 0) r = 0.05 * (rig.centre - rig.camera_centroid).norm();
    for (int k = 0; k < frames; ++k) {
      const double th = 2 * M_PI * k / frames;
      const Eigen::Vector3d eye = rig.camera_centroid + r * (std::cos(th) * a + std::sin(th) * b);
      out.push_back(look_at_pose(eye, rig.centre, rig.up));
    }
    return out;
  }
  // The orbit plane: through the centre, normal to up; e1 towards the first camera.
  const Eigen::Vector3d& up = rig.up;
  auto in_plane = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d { return v - v.dot(up) * up; };
  Eigen::Vector3d e1 = in_plane(centre_of(T_wc[0]) - rig.centre);
  e1 = e1.norm() > 1e-9 ? e1.normalized() : up.unitOrthogonal();
  const Eigen::Vector3d e2 = up.cross(e1);
  double height = 0;
  std::vector<double> radial;
  std::vector<Eigen::Vector2d> flat;
  for (const auto& T : T_wc) {
    const Eigen::Vector3d d = centre_of(T) - rig.centre;
    height += d.dot(up);
    radial.push_back(in_plane(d).norm());
    flat.emplace_back(d.dot(e1), d.dot(e2));
  }
  height /= double(T_wc.size());
  double r = median(radial);
  Eigen::Vector3d target = rig.centre;
  if (rig.layout == CameraLayout::kInside) {
    // Well inside the hull of the cameras (they saw the room from there), looking level.
    const double inradius = hull_inradius(convex_hull(flat));
    r = inradius > 0 ? 0.7 * inradius : 0.5 * *std::min_element(radial.begin(), radial.end());
    target = rig.centre + height * up;
  }
  for (int k = 0; k < frames; ++k) {
    const double th = 2 * M_PI * k / frames;
    const Eigen::Vector3d eye = rig.centre + height * up + r * (std::cos(th) * e1 + std::sin(th) * e2);
    out.push_back(look_at_pose(eye, target, up));
  }
  return out;
}

}  // namespace prism3d::math
