// Triangle verification of pairwise flows.
#include "core/sfm/flow_verification.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/sfm/dense_tracks.hpp"

namespace prism3d::sfm {
namespace {

struct Triangle {
  int e[3];          // indices into edges
  double agreement;  // fraction of jointly valid samples where direct and composed agree
};

// Agreement of a->c with a->b->c on a grid of a; -1 when too few samples are valid on all flows.
double triangle_agreement(const cv::Mat& ab, const cv::Mat& ba, const cv::Mat& bc, const cv::Mat& cb, const cv::Mat& ac,
                          const cv::Mat& ca, const TriangleCheckOptions& o) {
  const int step = std::max(2, ab.cols / 40);
  int valid = 0, agree = 0;
  for (int y = step / 2; y < ab.rows; y += step)
    for (int x = step / 2; x < ab.cols; x += step) {
      const cv::Point2f p(static_cast<float>(x), static_cast<float>(y));
      cv::Point2f q, r, s;
      if (!(forward_backward_error(ac, ca, p, &q) <= o.fb_px)) continue;
      if (!(forward_backward_error(ab, ba, p, &r) <= o.fb_px)) continue;
      if (!(forward_backward_error(bc, cb, r, &s) <= o.fb_px)) continue;
      ++valid;
      agree += std::hypot(q.x - s.x, q.y - s.y) <= o.agree_px;
    }
  return valid >= o.min_samples ? static_cast<double>(agree) / valid : -1.0;
}

}  // namespace

std::vector<EdgeVerdict> verify_by_triangles(const std::map<std::pair<int, int>, cv::Mat>& flows,
                                             const std::vector<std::pair<int, int>>& edges,
                                             const TriangleCheckOptions& options) {
  std::vector<EdgeVerdict> verdicts;
  std::map<std::pair<int, int>, int> index;
  for (auto [a, b] : edges) {
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    if (index.count(key) || !flows.count({a, b}) || !flows.count({b, a})) continue;
    index[key] = static_cast<int>(verdicts.size());
    verdicts.push_back({key.first, key.second, -1, true});
  }
  auto edge_of = [&](int a, int b) {
    const auto it = index.find({std::min(a, b), std::max(a, b)});
    return it == index.end() ? -1 : it->second;
  };
  std::vector<Triangle> triangles;
  std::vector<std::vector<int>> of_edge(verdicts.size());
  for (size_t i = 0; i < verdicts.size(); ++i) {
    const int a = verdicts[i].a, c = verdicts[i].b;
    for (size_t j = 0; j < verdicts.size(); ++j) {
      // Triangles a < b < c found once, from their edge (a, c).
      int b = -1;
      if (verdicts[j].a == a && verdicts[j].b > a && verdicts[j].b < c) b = verdicts[j].b;
      if (b < 0) continue;
      const int e_bc = edge_of(b, c);
      if (e_bc < 0) continue;
      const double agreement = triangle_agreement(flows.at({a, b}), flows.at({b, a}), flows.at({b, c}),
                                                  flows.at({c, b}), flows.at({a, c}), flows.at({c, a}), options);
      if (agreement < 0) continue;
      const int id = static_cast<int>(triangles.size());
      triangles.push_back({{static_cast<int>(i), static_cast<int>(j), e_bc}, agreement});
      for (int e : triangles.back().e) of_edge[e].push_back(id);
    }
  }
  // Greedy: drop the worst edge, which also retires its triangles, and score again.
  std::vector<bool> alive(triangles.size(), true);
  while (true) {
    int worst = -1;
    for (size_t e = 0; e < verdicts.size(); ++e) {
      if (!verdicts[e].kept) continue;
      double sum = 0;
      int count = 0;
      for (int t : of_edge[e])
        if (alive[t]) sum += triangles[t].agreement, ++count;
      verdicts[e].score = count ? sum / count : -1;
      if (count && verdicts[e].score < options.min_score && (worst < 0 || verdicts[e].score < verdicts[worst].score))
        worst = static_cast<int>(e);
    }
    if (worst < 0) break;
    verdicts[worst].kept = false;
    for (int t : of_edge[worst]) alive[t] = false;
  }
  return verdicts;
}

}  // namespace prism3d::sfm
