// View graphs for sequences and for unordered sets.
#include "core/sfm/view_graph.hpp"

#include "core/sfm/pair_flow.hpp"

#include <algorithm>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <set>

namespace prism3d::sfm {

std::vector<std::pair<int, int>> sequential_pairs(int count, const std::vector<int>& offsets, bool wrap) {
  std::set<std::pair<int, int>> pairs;
  for (int d : offsets)
    for (int k = 0; d > 0 && k + d < count; ++k) pairs.insert({k, k + d});
  for (int d : offsets)
    for (int k = count - d; wrap && d > 0 && 2 * d < count && k < count; ++k)
      if (k >= 0) pairs.insert({(k + d) % count, k});
  return {pairs.begin(), pairs.end()};
}

cv::Mat thumbnail_similarity(const std::vector<cv::Mat>& grey) {
  const int n = static_cast<int>(grey.size());
  cv::Mat sim(n, n, CV_64F, cv::Scalar(1.0));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) sim.at<double>(i, j) = sim.at<double>(j, i) = thumbnail_shift(grey[i], grey[j]).ncc;
  return sim;
}

std::vector<std::pair<int, int>> similarity_pairs(const cv::Mat& similarity, int neighbours, bool spanning_tree,
                                                  double min_similarity) {
  const int n = similarity.rows;
  std::set<std::pair<int, int>> pairs;
  auto add = [&](int a, int b) { pairs.insert({std::min(a, b), std::max(a, b)}); };
  for (int i = 0; i < n; ++i) {
    std::vector<int> idx;
    for (int j = 0; j < n; ++j)
      if (j != i) idx.push_back(j);
    std::sort(idx.begin(), idx.end(),
              [&](int a, int b) { return similarity.at<double>(i, a) > similarity.at<double>(i, b); });
    for (int k = 0; k < std::min<int>(neighbours, idx.size()); ++k)
      if (similarity.at<double>(i, idx[k]) >= min_similarity) add(i, idx[k]);
  }
  if (!spanning_tree) return {pairs.begin(), pairs.end()};
  // Prim's maximum spanning tree.
  std::vector<bool> in(n, false);
  std::vector<double> best(n, -1e9);
  std::vector<int> from(n, -1);
  if (n > 0) best[0] = 0;
  for (int it = 0; it < n; ++it) {
    int u = -1;
    for (int v = 0; v < n; ++v)
      if (!in[v] && (u < 0 || best[v] > best[u])) u = v;
    in[u] = true;
    if (from[u] >= 0) add(from[u], u);
    for (int v = 0; v < n; ++v)
      if (!in[v] && similarity.at<double>(u, v) > best[v]) {
        best[v] = similarity.at<double>(u, v);
        from[v] = u;
      }
  }
  return {pairs.begin(), pairs.end()};
}

}  // namespace prism3d::sfm
