// Pre-aligned, multi-hypothesis DIS flow between two views.
#include "core/sfm/pair_flow.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace prism3d::sfm {
namespace {

// Far outside any working image (≤ 640 px) but inside the int16 range of the packed flow.
constexpr float kOutside = -1000.0f;

cv::Mat thumbnail(const cv::Mat& grey, int width) {
  const double s = static_cast<double>(grey.cols) / width;
  const int height = std::max(8, static_cast<int>(std::lround(grey.rows / s)));
  cv::Mat t, f;
  cv::resize(grey, t, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  t.convertTo(f, CV_32F);
  cv::GaussianBlur(f, f, cv::Size(0, 0), 0.8);
  return f;
}

// NCC of a(x) against b(x + d) over their overlap.
double ncc_at(const cv::Mat& a, const cv::Mat& b, int dx, int dy) {
  const int x0 = std::max(0, -dx), x1 = std::min(a.cols, a.cols - dx);
  const int y0 = std::max(0, -dy), y1 = std::min(a.rows, a.rows - dy);
  if (x1 - x0 < 4 || y1 - y0 < 4) return -1;
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (int y = y0; y < y1; ++y) {
    const float* ra = a.ptr<float>(y);
    const float* rb = b.ptr<float>(y + dy);
    for (int x = x0; x < x1; ++x) {
      const double u = ra[x], v = rb[x + dx];
      sa += u, sb += v, saa += u * u, sbb += v * v, sab += u * v;
    }
  }
  const double n = static_cast<double>(x1 - x0) * (y1 - y0);
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  if (va <= 1e-6 * n || vb <= 1e-6 * n) return -1;
  return (sab - sa * sb / n) / std::sqrt(va * vb);
}

double overlap_of(const cv::Mat& a, int dx, int dy) {
  return std::max(0.0, 1.0 - std::abs(dx) / double(a.cols)) * std::max(0.0, 1.0 - std::abs(dy) / double(a.rows));
}

// a-pixel -> b-pixel under H (pixel-index convention).
inline cv::Point2f apply(const cv::Matx33d& H, float x, float y) {
  const double w = H(2, 0) * x + H(2, 1) * y + H(2, 2);
  return {static_cast<float>((H(0, 0) * x + H(0, 1) * y + H(0, 2)) / w),
          static_cast<float>((H(1, 0) * x + H(1, 1) * y + H(1, 2)) / w)};
}

bool is_identity(const cv::Matx33d& H) { return cv::norm(H - cv::Matx33d::eye()) < 1e-9; }

// Dense flow a -> b (CV_32FC2) with b pre-warped by H: DIS only has to find what H misses.
cv::Mat flow_with(cv::DISOpticalFlow& dis, const cv::Mat& a, const cv::Mat& b, const cv::Matx33d& H) {
  cv::Mat flow;
  if (is_identity(H)) {
    dis.calc(a, b, flow);
    return flow;
  }
  cv::Mat warped;  // warped(x) = b(H x)
  cv::warpPerspective(b, warped, H, a.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  dis.calc(a, warped, flow);
  for (int y = 0; y < flow.rows; ++y) {
    auto* row = flow.ptr<cv::Vec2f>(y);
    for (int x = 0; x < flow.cols; ++x) {
      const cv::Point2f q = apply(H, x + row[x][0], y + row[x][1]);
      if (q.x < 0 || q.y < 0 || q.x > b.cols - 1 || q.y > b.rows - 1 || !std::isfinite(q.x) || !std::isfinite(q.y))
        row[x] = cv::Vec2f(kOutside, kOutside);
      else
        row[x] = cv::Vec2f(q.x - x, q.y - y);
    }
  }
  return flow;
}

cv::Vec2f bilinear(const cv::Mat& flow, float x, float y) {
  const int x0 = std::clamp(static_cast<int>(x), 0, flow.cols - 2),
            y0 = std::clamp(static_cast<int>(y), 0, flow.rows - 2);
  const float ax = x - x0, ay = y - y0;
  const auto* r0 = flow.ptr<cv::Vec2f>(y0);
  const auto* r1 = flow.ptr<cv::Vec2f>(y0 + 1);
  return (1 - ay) * ((1 - ax) * r0[x0] + ax * r0[x0 + 1]) + ay * ((1 - ax) * r1[x0] + ax * r1[x0 + 1]);
}

// Keeps, per pixel, the candidate flow with the smallest FB error.
void merge_into(cv::Mat& best, cv::Mat& best_err, const cv::Mat& flow, const cv::Mat& err) {
  if (best.empty()) {
    best = flow.clone();
    best_err = err.clone();
    return;
  }
  for (int y = 0; y < flow.rows; ++y) {
    auto* b = best.ptr<cv::Vec2f>(y);
    float* be = best_err.ptr<float>(y);
    const auto* f = flow.ptr<cv::Vec2f>(y);
    const float* e = err.ptr<float>(y);
    for (int x = 0; x < flow.cols; ++x)
      if (e[x] < be[x]) {
        be[x] = e[x];
        b[x] = f[x];
      }
  }
}

// Homography explaining the FB-consistent part of a flow (RANSAC), or nullopt-like identity flag.
bool fit_homography(const cv::Mat& flow, const cv::Mat& err, cv::Matx33d* H) {
  std::vector<cv::Point2f> from, to;
  const int step = std::max(2, flow.cols / 60);
  int samples = 0;
  for (int y = step / 2; y < flow.rows; y += step)
    for (int x = step / 2; x < flow.cols; x += step) {
      ++samples;
      if (!(err.at<float>(y, x) <= 1.0f)) continue;
      const cv::Vec2f f = flow.at<cv::Vec2f>(y, x);
      from.emplace_back(x, y);
      to.emplace_back(x + f[0], y + f[1]);
    }
  if (from.size() < 40) return false;
  std::vector<unsigned char> mask;
  const double thr = std::max(1.5, 0.01 * flow.cols);
  cv::Mat h = cv::findHomography(from, to, cv::RANSAC, thr, mask, 2000, 0.995);
  if (h.empty()) return false;
  const int inliers = static_cast<int>(std::count(mask.begin(), mask.end(), 1));
  if (inliers < std::max<int>(30, static_cast<int>(0.1 * samples))) return false;
  *H = cv::Matx33d(h);
  const double det = (*H)(0, 0) * (*H)(1, 1) - (*H)(0, 1) * (*H)(1, 0);
  return std::isfinite(det) && det > 0.3 && det < 3.0;
}

// Epipolar verification of a merged flow: a fundamental matrix (RANSAC) from FB-consistent grid
// samples; pixels whose correspondence is far from its epipolar line are marked as leaving the
// image. Periodic texture (tiles, bricks) can be FB-consistent under a wrong pre-alignment, but
// not consistent with the epipolar geometry of the rest of the view.
void epipolar_filter(cv::Mat& fwd, const cv::Mat& err, cv::Mat& bwd) {
  std::vector<cv::Point2f> from, to;
  const int step = std::max(2, fwd.cols / 60);
  for (int y = step / 2; y < fwd.rows; y += step)
    for (int x = step / 2; x < fwd.cols; x += step) {
      if (!(err.at<float>(y, x) <= 1.0f)) continue;
      const cv::Vec2f f = fwd.at<cv::Vec2f>(y, x);
      from.emplace_back(x, y);
      to.emplace_back(x + f[0], y + f[1]);
    }
  if (from.size() < 30) return;
  const double thr = std::max(1.0, 0.005 * fwd.cols);
  cv::Mat Fm = cv::findFundamentalMat(from, to, cv::FM_RANSAC, thr, 0.999, 2000);
  if (Fm.rows != 3 || Fm.cols != 3) return;
  const cv::Matx33d F(Fm);
  auto sampson = [](const cv::Matx33d& F, double x, double y, double u, double v) {
    const cv::Vec3d p(x, y, 1), q(u, v, 1);
    const cv::Vec3d Fp = F * p, Ftq = F.t() * q;
    const double e = q.dot(Fp);
    const double d = Fp[0] * Fp[0] + Fp[1] * Fp[1] + Ftq[0] * Ftq[0] + Ftq[1] * Ftq[1];
    return d > 0 ? e * e / d : 0.0;
  };
  const double max_sq = 4 * thr * thr;  // twice the RANSAC threshold
  for (int y = 0; y < fwd.rows; ++y) {
    auto* f = fwd.ptr<cv::Vec2f>(y);
    for (int x = 0; x < fwd.cols; ++x)
      if (sampson(F, x, y, x + f[x][0], y + f[x][1]) > max_sq) f[x] = cv::Vec2f(kOutside, kOutside);
  }
  for (int y = 0; y < bwd.rows; ++y) {
    auto* g = bwd.ptr<cv::Vec2f>(y);
    for (int x = 0; x < bwd.cols; ++x)
      if (sampson(F, x + g[x][0], y + g[x][1], x, y) > max_sq) g[x] = cv::Vec2f(kOutside, kOutside);
  }
}

}  // namespace

cv::Mat forward_backward_errors(const cv::Mat& fwd, const cv::Mat& bwd) {
  cv::Mat err(fwd.size(), CV_32F);
  for (int y = 0; y < fwd.rows; ++y) {
    const auto* f = fwd.ptr<cv::Vec2f>(y);
    float* e = err.ptr<float>(y);
    for (int x = 0; x < fwd.cols; ++x) {
      const float qx = x + f[x][0], qy = y + f[x][1];
      if (qx < 0 || qy < 0 || qx > bwd.cols - 1 || qy > bwd.rows - 1) {
        e[x] = std::numeric_limits<float>::infinity();
        continue;
      }
      const cv::Vec2f g = bilinear(bwd, qx, qy);
      e[x] = std::hypot(f[x][0] + g[0], f[x][1] + g[1]);
    }
  }
  return err;
}

ThumbnailShift thumbnail_shift(const cv::Mat& a, const cv::Mat& b, double min_overlap) {
  ThumbnailShift best;
  constexpr int kCoarse = 48, kFine = 96;
  const cv::Mat ca = thumbnail(a, kCoarse), cb = thumbnail(b, kCoarse);
  double best_score = -1e9;
  int bx = 0, by = 0;
  for (int dy = -ca.rows + 1; dy < ca.rows; ++dy)
    for (int dx = -ca.cols + 1; dx < ca.cols; ++dx) {
      const double ov = overlap_of(ca, dx, dy);
      if (ov < min_overlap) continue;
      // A slight preference for larger overlaps: small overlaps correlate by chance more easily.
      const double score = ncc_at(ca, cb, dx, dy) - 0.1 * (1 - ov);
      if (score > best_score) best_score = score, bx = dx, by = dy;
    }
  const cv::Mat fa = thumbnail(a, kFine), fb = thumbnail(b, kFine);
  const double r = static_cast<double>(fa.cols) / ca.cols;
  const int cx = static_cast<int>(std::lround(bx * r)), cy = static_cast<int>(std::lround(by * r));
  best_score = -1e9;
  for (int dy = cy - 2; dy <= cy + 2; ++dy)
    for (int dx = cx - 2; dx <= cx + 2; ++dx) {
      const double ov = overlap_of(fa, dx, dy);
      if (ov < 0.5 * min_overlap) continue;
      const double ncc = ncc_at(fa, fb, dx, dy);
      const double score = ncc - 0.1 * (1 - ov);
      if (score > best_score) {
        best_score = score;
        best.ncc = ncc;
        best.overlap = ov;
        best.shift =
            cv::Point2d(dx * static_cast<double>(a.cols) / fa.cols, dy * static_cast<double>(a.rows) / fa.rows);
      }
    }
  return best;
}

PairFlow compute_pair_flow(cv::DISOpticalFlow& dis, const cv::Mat& a, const cv::Mat& b) {
  PairFlow out;
  cv::Mat fwd, fwd_err, bwd, bwd_err;
  auto add = [&](const cv::Matx33d& H) {
    const cv::Mat f = flow_with(dis, a, b, H);
    const cv::Mat g = flow_with(dis, b, a, H.inv());
    merge_into(fwd, fwd_err, f, forward_backward_errors(f, g));
    merge_into(bwd, bwd_err, g, forward_backward_errors(g, f));
    ++out.hypotheses;
  };
  add(cv::Matx33d::eye());
  const ThumbnailShift s = thumbnail_shift(a, b);
  if (std::hypot(s.shift.x, s.shift.y) > 1.5) add(cv::Matx33d(1, 0, s.shift.x, 0, 1, s.shift.y, 0, 0, 1));
  cv::Matx33d H;
  if (fit_homography(fwd, fwd_err, &H)) add(H);
  // The merged fields must be FB-checked against each other, not per hypothesis.
  fwd_err = forward_backward_errors(fwd, bwd);
  epipolar_filter(fwd, fwd_err, bwd);
  fwd_err = forward_backward_errors(fwd, bwd);
  out.consistent_fraction = cv::countNonZero(fwd_err <= 1.0f) / static_cast<double>(fwd_err.total());
  for (cv::Mat* m : {&fwd, &bwd}) {
    cv::Mat packed;
    m->convertTo(packed, CV_16SC2, kFlowScale);
    (m == &fwd ? out.forward : out.backward) = packed;
  }
  return out;
}

}  // namespace prism3d::sfm
