// Dense-flow tracks: DIS flow along view-graph edges, chained from query frames, FB-checked.
#include "core/sfm/dense_tracks.hpp"

#include "core/sfm/flow_verification.hpp"
#include "core/sfm/pair_flow.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <queue>
#include <set>

namespace prism3d::sfm {
namespace {

// Bilinear flow at p (pixel-index convention); p must be inside [0, W-1] x [0, H-1].
cv::Point2f sample_flow(const cv::Mat& flow, const cv::Point2f& p) {
  const int x0 = std::min(static_cast<int>(p.x), flow.cols - 2);
  const int y0 = std::min(static_cast<int>(p.y), flow.rows - 2);
  const float ax = p.x - x0, ay = p.y - y0;
  const auto* r0 = flow.ptr<cv::Vec2s>(y0);
  const auto* r1 = flow.ptr<cv::Vec2s>(y0 + 1);
  cv::Point2f out;
  for (int c = 0; c < 2; ++c) {
    const float v =
        (1 - ay) * ((1 - ax) * r0[x0][c] + ax * r0[x0 + 1][c]) + ay * ((1 - ax) * r1[x0][c] + ax * r1[x0 + 1][c]);
    (c == 0 ? out.x : out.y) = v / kFlowScale;
  }
  return out;
}

bool inside(const cv::Mat& m, const cv::Point2f& p) {
  return p.x >= 0 && p.y >= 0 && p.x <= m.cols - 1 && p.y <= m.rows - 1;
}

// Grid points of the query frame, skipping cells whose mean gradient is too weak for flow and
// cells that tracks from earlier query frames already cover (covered: one flag per cell).
std::vector<cv::Point2f> query_points(const cv::Mat& grey, const TrackingOptions& o, const std::vector<bool>& covered) {
  cv::Mat gx, gy, mag;
  cv::Sobel(grey, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(grey, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  cv::magnitude(gx, gy, mag);
  const int s = std::max(2, o.grid_spacing);
  struct Cell {
    cv::Point2f centre;
    double gradient;
  };
  std::vector<Cell> cells;
  for (int y = 0; y + s <= grey.rows; y += s)
    for (int x = 0; x + s <= grey.cols; x += s)
      cells.push_back({cv::Point2f(x + 0.5f * (s - 1), y + 0.5f * (s - 1)), cv::mean(mag(cv::Rect(x, y, s, s)))[0]});
  if (cells.empty()) return {};
  std::vector<double> g;
  for (const auto& c : cells) g.push_back(c.gradient);
  std::nth_element(g.begin(), g.begin() + g.size() / 2, g.end());
  const double threshold = std::max(o.min_cell_gradient, o.relative_cell_gradient * g[g.size() / 2]);
  std::vector<cv::Point2f> pts;
  for (size_t i = 0; i < cells.size(); ++i)
    if (cells[i].gradient >= threshold && (covered.empty() || !covered[i])) pts.push_back(cells[i].centre);
  return pts;
}

// A view whose best pair is far less consistent than the typical view's best is unrelated to
// the others (noise, another scene): at a low working resolution DIS still finds 20-30 %
// chance-consistent pixels there, enough for PnP to "register" it at a neighbour's pose.
// Real views under the heaviest blur stay above 0.6 x the median (docs/benchmarks.md#the-builtin-sfms-rules).
std::vector<bool> unrelated_views(const std::vector<PairReport>& pairs, int n, double ratio) {
  std::vector<double> best(n, 0.0);
  for (const auto& p : pairs) {
    best[p.a] = std::max(best[p.a], p.consistent_fraction);
    best[p.b] = std::max(best[p.b], p.consistent_fraction);
  }
  std::vector<double> seen;
  for (double b : best)
    if (b > 0) seen.push_back(b);
  double median = 0;
  if (!seen.empty()) {
    std::nth_element(seen.begin(), seen.begin() + seen.size() / 2, seen.end());
    median = seen[seen.size() / 2];
  }
  std::vector<bool> out(n);
  for (int i = 0; i < n; ++i) out[i] = best[i] < ratio * median;
  return out;
}

}  // namespace

bool wide_sequence_steps(const std::vector<PairReport>& pairs, const std::map<std::pair<int, int>, int>& offset,
                         double ratio) {
  std::vector<double> near, next;
  for (const auto& p : pairs) {
    const auto it = offset.find({std::min(p.a, p.b), std::max(p.a, p.b)});
    if (it == offset.end()) continue;
    if (it->second == 1) near.push_back(p.consistent_fraction);
    if (it->second == 2) next.push_back(p.consistent_fraction);
  }
  if (near.empty() || next.empty() || !(ratio > 0)) return false;
  auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  return median(next) < ratio * median(near);
}

double forward_backward_error(const cv::Mat& forward, const cv::Mat& backward, const cv::Point2f& p,
                              cv::Point2f* moved) {
  const cv::Point2f q = p + sample_flow(forward, p);
  if (!inside(backward, q)) return std::numeric_limits<double>::infinity();
  const cv::Point2f back = q + sample_flow(backward, q);
  if (moved) *moved = q;
  return std::hypot(back.x - p.x, back.y - p.y);
}

TrackingResult track_dense(const std::vector<cv::Mat>& grey, const std::vector<std::pair<int, int>>& edges,
                           const TrackingOptions& options, const std::set<std::pair<int, int>>& guessed,
                           const std::map<std::pair<int, int>, int>& sequence_offset) {
  TrackingResult result;
  const int n = static_cast<int>(grey.size());
  if (n < 2) return result;
  std::map<std::pair<int, int>, cv::Mat> flows;  // (from, to) -> flow
  std::vector<std::vector<int>> adjacent(n);
  std::set<std::pair<int, int>> done;
  for (auto [a, b] : edges) {
    if (a == b || a < 0 || b < 0 || a >= n || b >= n) continue;
    if (!done.insert({std::min(a, b), std::max(a, b)}).second) continue;
    result.pairs.push_back({a, b, 0.0});
  }
  // The pairs' flows are independent and DIS is deterministic: they are computed `threads` at a
  // time, each thread with its own DIS instance.
  const int count = static_cast<int>(result.pairs.size());
  std::vector<PairFlow> computed(count);  // one per result.pairs entry
#pragma omp parallel num_threads(std::max(1, std::min(options.threads, count)))
  {
    auto dis = cv::DISOpticalFlow::create(options.dis_preset);
    if (options.dis_finest_scale >= 0) dis->setFinestScale(options.dis_finest_scale);
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < count; ++k) {
      const int a = result.pairs[k].a, b = result.pairs[k].b;
      PairFlow& f = computed[k];
      if (options.blur_paths.size() == grey.size())
        f = compute_pair_flow(*dis, blur_along(grey[a], options.blur_paths[b]),
                              blur_along(grey[b], options.blur_paths[a]));
      else
        f = compute_pair_flow(*dis, grey[a], grey[b]);
      if (f.consistent_fraction < options.min_consistent_fraction)
        f.forward.release(), f.backward.release();  // not used below
    }
  }
  for (int k = 0; k < count; ++k) result.pairs[k].consistent_fraction = computed[k].consistent_fraction;
  result.wide_steps = wide_sequence_steps(result.pairs, sequence_offset, options.min_wide_step_ratio);
  if (result.wide_steps && options.drop_wide_steps)
    for (size_t k = 0; k < computed.size(); ++k) {
      const int a = result.pairs[k].a, b = result.pairs[k].b;
      const auto it = sequence_offset.find({std::min(a, b), std::max(a, b)});
      if (it != sequence_offset.end() && it->second >= 2) result.pairs[k].wide_step = true;
    }
  const std::vector<bool> unrelated = unrelated_views(result.pairs, n, options.min_view_consistency_ratio);
  for (int i = 0; i < n; ++i)
    if (unrelated[i]) result.unrelated_views.push_back(i);
  for (size_t k = 0; k < computed.size(); ++k) {
    const int a = result.pairs[k].a, b = result.pairs[k].b;
    // A pair whose flow is mostly inconsistent links unrelated views: its few "consistent"
    // pixels are chance agreements that would only seed outlier tracks.
    if (result.pairs[k].consistent_fraction < options.min_consistent_fraction) continue;
    if (result.pairs[k].wide_step) continue;
    if (unrelated[a] || unrelated[b]) continue;
    flows[{a, b}] = std::move(computed[k].forward);
    flows[{b, a}] = std::move(computed[k].backward);
  }
  for (EdgeVerdict v : verify_by_triangles(flows, edges, options.triangles)) {
    if (v.kept && v.score < options.triangles.min_score && guessed.count({std::min(v.a, v.b), std::max(v.a, v.b)}))
      v.kept = false;  // an unconfirmed guess
    for (auto& p : result.pairs)
      if (p.a == v.a && p.b == v.b) p.triangle_score = v.score, p.kept = v.kept;
    if (!v.kept) {
      flows.erase({v.a, v.b});
      flows.erase({v.b, v.a});
      continue;
    }
    adjacent[v.a].push_back(v.b);
    adjacent[v.b].push_back(v.a);
    result.flows += 2;
  }

  // Cells of the seed grid (row-major, as query_points builds them) that tracks already cover.
  const int s = std::max(2, options.grid_spacing);
  const int cells_x = grey[0].cols / s, cells_y = grey[0].rows / s;
  std::vector<std::vector<bool>> covered(n, std::vector<bool>(static_cast<size_t>(cells_x) * cells_y, false));
  auto cover = [&](int image, const cv::Point2f& p) {
    const int cx = static_cast<int>(p.x) / s, cy = static_cast<int>(p.y) / s;
    if (cx >= 0 && cy >= 0 && cx < cells_x && cy < cells_y)
      covered[image][static_cast<size_t>(cy) * cells_x + cx] = true;
  };
  const int q_count = options.query_frames <= 0 ? n : std::clamp(options.query_frames, 1, n);
  const float inf = std::numeric_limits<float>::infinity();
  double fb_sum = 0;
  long fb_count = 0;
  for (int k = 0; k < q_count; ++k) {
    const int q = std::clamp(static_cast<int>(std::lround((k + 0.5) * n / q_count - 0.5)), 0, n - 1);
    const std::vector<cv::Point2f> seeds = query_points(grey[q], options, covered[q]);
    const size_t m = seeds.size();
    std::vector<std::vector<cv::Point2f>> pos(n, std::vector<cv::Point2f>(m));
    std::vector<std::vector<float>> err(n, std::vector<float>(m, inf));  // accumulated FB error
    pos[q] = seeds;
    std::fill(err[q].begin(), err[q].end(), 0.0f);
    // Breadth-first over the view graph: each frame takes, per point, the best chain through any
    // frame already reached. Errors of a chain add like a random walk.
    std::vector<int> order{q};
    std::vector<bool> reached(n, false);
    reached[q] = true;
    for (size_t head = 0; head < order.size(); ++head)
      for (int j : adjacent[order[head]])
        if (!reached[j]) {
          reached[j] = true;
          order.push_back(j);
        }
    for (size_t oi = 1; oi < order.size(); ++oi) {
      const int j = order[oi];
      for (int i : adjacent[j]) {
        if (!reached[i] || std::find(order.begin(), order.begin() + oi, i) == order.begin() + oi) continue;
        const cv::Mat& fwd = flows.at({i, j});
        const cv::Mat& bwd = flows.at({j, i});
        for (size_t p = 0; p < m; ++p) {
          if (!std::isfinite(err[i][p])) continue;
          cv::Point2f moved;
          const double fb = forward_backward_error(fwd, bwd, pos[i][p], &moved);
          if (!(fb <= options.fb_threshold)) continue;
          const float acc = static_cast<float>(std::sqrt(double(err[i][p]) * err[i][p] + fb * fb));
          if (acc <= 1.5 * options.fb_threshold && acc < err[j][p]) {
            err[j][p] = acc;
            pos[j][p] = moved;
          }
        }
      }
    }
    for (size_t p = 0; p < m; ++p) {
      SfmTrack track;
      for (int f = 0; f < n; ++f)
        if (std::isfinite(err[f][p])) {
          SfmObservation o;
          o.image = f;
          o.xy = Eigen::Vector2d(pos[f][p].x + 0.5, pos[f][p].y + 0.5);  // -> COLMAP convention
          o.fb_error = err[f][p];
          track.obs.push_back(o);
        }
      if (static_cast<int>(track.obs.size()) < std::max(2, options.min_track_length)) continue;
      for (const auto& o : track.obs) cover(o.image, cv::Point2f(o.xy.x() - 0.5f, o.xy.y() - 0.5f));
      for (const auto& o : track.obs) {
        fb_sum += o.fb_error;
        ++fb_count;
      }
      result.tracks.push_back(std::move(track));
    }
  }
  result.mean_fb_error = fb_count ? fb_sum / fb_count : 0;
  return result;
}

}  // namespace prism3d::sfm
