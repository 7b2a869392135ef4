// APE, rotation error and the both-directions sub-frame comparison.
#include "core/eval/pose_error.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/error.hpp"

namespace prism3d::eval {

double rotation_error_deg(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R2) {
  // Same angle as acos(clamp((tr M − 1)/2)), but atan2 with sinθ = ‖vee(M − Mᵀ)‖/2 keeps full
  // precision near 0 where acos loses half the digits.
  const Eigen::Matrix3d M = R1 * R2.transpose();
  const double c = std::clamp((M.trace() - 1.0) / 2.0, -1.0, 1.0);
  const double s = 0.5 * Eigen::Vector3d(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1)).norm();
  return std::atan2(s, c) * 180.0 / 3.14159265358979323846;
}

double scene_radius(std::span<const Eigen::Vector3d> centres) {
  if (centres.size() < 2) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& c : centres) mean += c;
  mean /= static_cast<double>(centres.size());
  double r = 0;
  for (const auto& c : centres) r = std::max(r, (c - mean).norm());
  return r;
}

ErrorStats error_stats(std::span<const double> errors) {
  ErrorStats s;
  if (errors.empty()) return s;
  std::vector<double> sorted(errors.begin(), errors.end());
  std::sort(sorted.begin(), sorted.end());
  double sum = 0, sum2 = 0;
  for (double e : sorted) sum += e, sum2 += e * e;
  const std::size_t n = sorted.size();
  s.rmse = std::sqrt(sum2 / n);
  s.mean = sum / n;
  s.median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  s.max = sorted.back();
  return s;
}

namespace {

// The rotation nearest (Frobenius) to a sum of rotation matrices.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& sum) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0) U.col(2) *= -1;
  return U * svd.matrixV().transpose();
}

std::vector<Eigen::Vector3d> centres_of(std::span<const Eigen::Matrix4d> poses) {
  std::vector<Eigen::Vector3d> c;
  c.reserve(poses.size());
  for (const auto& T : poses) c.push_back(T.topRightCorner<3, 1>());
  return c;
}

ApeResult ape_with_alignment(std::span<const Eigen::Matrix4d> est, std::span<const Eigen::Matrix4d> gt,
                             const Similarity3& sim) {
  ApeResult r;
  r.count = est.size();
  r.alignment = sim;
  std::vector<double> te(est.size()), re(est.size());
  for (std::size_t i = 0; i < est.size(); ++i) {
    te[i] = (sim.apply(est[i].topRightCorner<3, 1>()) - gt[i].topRightCorner<3, 1>()).norm();
    re[i] = rotation_error_deg(sim.R * est[i].topLeftCorner<3, 3>(), gt[i].topLeftCorner<3, 3>());
  }
  r.translation = error_stats(te);
  r.rotation_deg = error_stats(re);
  const Eigen::Matrix3d R_star = align_poses(est, gt).R;
  for (std::size_t i = 0; i < est.size(); ++i)
    re[i] = rotation_error_deg(R_star * est[i].topLeftCorner<3, 3>(), gt[i].topLeftCorner<3, 3>());
  r.rotation_aligned_deg = error_stats(re);
  r.gt_radius = scene_radius(centres_of(gt));
  r.relative_rmse = r.gt_radius > 0 ? r.translation.rmse / r.gt_radius : std::numeric_limits<double>::quiet_NaN();
  return r;
}

void check_sizes(std::size_t a, std::size_t b, const std::string& what) {
  if (a != b)
    throw Error("pose error: " + std::to_string(a) + " estimated " + what + " but " + std::to_string(b) +
                " ground-truth " + what);
}

std::vector<Eigen::Matrix4d> flatten(const std::vector<std::vector<Eigen::Matrix4d>>& sub,
                                     const std::vector<bool>& rev) {
  std::vector<Eigen::Matrix4d> out;
  for (std::size_t i = 0; i < sub.size(); ++i) {
    if (rev[i])
      out.insert(out.end(), sub[i].rbegin(), sub[i].rend());
    else
      out.insert(out.end(), sub[i].begin(), sub[i].end());
  }
  return out;
}

// Squared error of exposure i under `sim`, one direction.
double exposure_cost(const std::vector<Eigen::Matrix4d>& est, const std::vector<Eigen::Matrix4d>& gt,
                     const Similarity3& sim, bool reversed) {
  double c = 0;
  const std::size_t n = est.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Matrix4d& e = est[reversed ? n - 1 - k : k];
    c += (sim.apply(e.topRightCorner<3, 1>()) - gt[k].topRightCorner<3, 1>()).squaredNorm();
  }
  return c;
}

}  // namespace

ApeResult compute_ape(std::span<const Eigen::Matrix4d> est_T_wc, std::span<const Eigen::Matrix4d> gt_T_wc,
                      AlignMode mode) {
  check_sizes(est_T_wc.size(), gt_T_wc.size(), "poses");
  const auto ce = centres_of(est_T_wc), cg = centres_of(gt_T_wc);
  return ape_with_alignment(est_T_wc, gt_T_wc, align_points(ce, cg, mode));
}

DirectionalApeResult compute_ape_both_directions(const std::vector<std::vector<Eigen::Matrix4d>>& est_subframes,
                                                 const std::vector<std::vector<Eigen::Matrix4d>>& gt_subframes,
                                                 AlignMode mode, bool per_exposure) {
  check_sizes(est_subframes.size(), gt_subframes.size(), "exposures");
  for (std::size_t i = 0; i < est_subframes.size(); ++i)
    check_sizes(est_subframes[i].size(), gt_subframes[i].size(), "sub-frames of exposure " + std::to_string(i));
  const std::size_t m = est_subframes.size();
  const std::vector<bool> forward(m, false);
  const auto gt = flatten(gt_subframes, forward);

  DirectionalApeResult out;
  if (!per_exposure) {
    const std::vector<bool> backward(m, true);
    const auto ef = flatten(est_subframes, forward), eb = flatten(est_subframes, backward);
    const ApeResult a = compute_ape(ef, gt, mode), b = compute_ape(eb, gt, mode);
    const bool use_b = b.translation.rmse < a.translation.rmse;
    out.ape = use_b ? b : a;
    out.reversed = use_b ? backward : forward;
    return out;
  }
  // Exposure centroids do not depend on the direction: they give a first alignment.
  std::vector<Eigen::Vector3d> ce, cg;
  for (std::size_t i = 0; i < m; ++i) {
    if (est_subframes[i].empty()) continue;
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    for (const auto& T : est_subframes[i]) a += T.topRightCorner<3, 1>();
    for (const auto& T : gt_subframes[i]) b += T.topRightCorner<3, 1>();
    ce.push_back(a / static_cast<double>(est_subframes[i].size()));
    cg.push_back(b / static_cast<double>(gt_subframes[i].size()));
  }
  Similarity3 sim;
  if (ce.size() >= 3 || mode == AlignMode::kNone) {
    sim = align_points(ce, cg, mode);
  } else {
    sim = align_points(centres_of(flatten(est_subframes, forward)), centres_of(gt), mode);
  }
  std::vector<bool> rev(m, false);
  for (int round = 0; round < 5; ++round) {
    std::vector<bool> next(m);
    for (std::size_t i = 0; i < m; ++i)
      next[i] = exposure_cost(est_subframes[i], gt_subframes[i], sim, true) <
                exposure_cost(est_subframes[i], gt_subframes[i], sim, false);
    const bool stable = round > 0 && next == rev;
    rev = next;
    const auto est = flatten(est_subframes, rev);
    sim = align_points(centres_of(est), centres_of(gt), mode);
    if (stable) break;
  }
  const auto est = flatten(est_subframes, rev);
  out.ape = ape_with_alignment(est, gt, sim);
  out.reversed = rev;
  return out;
}

Similarity3 align_poses(std::span<const Eigen::Matrix4d> est, std::span<const Eigen::Matrix4d> gt) {
  if (est.size() != gt.size() || est.empty())
    throw Error("align_poses: " + std::to_string(est.size()) + " estimated poses but " + std::to_string(gt.size()) +
                " ground-truth poses");
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d me = Eigen::Vector3d::Zero(), mg = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < est.size(); ++i) {
    sum += gt[i].topLeftCorner<3, 3>() * est[i].topLeftCorner<3, 3>().transpose();
    me += est[i].topRightCorner<3, 1>();
    mg += gt[i].topRightCorner<3, 1>();
  }
  me /= static_cast<double>(est.size());
  mg /= static_cast<double>(est.size());
  Similarity3 s;
  s.R = nearest_rotation(sum);
  double num = 0, den = 0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Eigen::Vector3d e = s.R * (est[i].topRightCorner<3, 1>() - me);
    num += e.dot(gt[i].topRightCorner<3, 1>() - mg);
    den += e.squaredNorm();
  }
  s.scale = den > 0 && num > 0 ? num / den : 1.0;  // a single pose or coincident centres: no scale
  s.t = mg - s.scale * s.R * me;
  return s;
}

Eigen::Matrix4d mean_pose(std::span<const Eigen::Matrix4d> T_wc) {
  if (T_wc.empty()) throw Error("mean_pose: no poses");
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& T : T_wc) sum += T.topLeftCorner<3, 3>(), c += T.topRightCorner<3, 1>();
  Eigen::Matrix4d out = Eigen::Matrix4d::Identity();
  out.topLeftCorner<3, 3>() = nearest_rotation(sum);
  out.topRightCorner<3, 1>() = c / static_cast<double>(T_wc.size());
  return out;
}

}  // namespace prism3d::eval
