// SIFT tracks: detect, match pairs (ratio test, mutual), verify by a fundamental matrix, join
// matches into tracks and drop tracks that join two features of one image.
#include "core/sfm/feature_tracks.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <numeric>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

namespace prism3d::sfm {
namespace {

struct Features {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  // CV_32F, one row per keypoint
};

// Best match of every row of `from` in `to`, or -1 where the ratio test fails.
std::vector<int> ratio_matches(const cv::Mat& from, const cv::Mat& to, double ratio) {
  std::vector<int> out(from.rows, -1);
  if (from.empty() || to.rows < 2) return out;
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(from, to, knn, 2);
  for (const auto& m : knn)
    if (m.size() == 2 && m[0].distance < ratio * m[1].distance) out[m[0].queryIdx] = m[0].trainIdx;
  return out;
}

std::vector<std::pair<int, int>> verified_matches(const Features& a, const Features& b, const FeatureOptions& o) {
  const std::vector<int> ab = ratio_matches(a.descriptors, b.descriptors, o.ratio);
  std::vector<int> ba;
  if (o.cross_check) ba = ratio_matches(b.descriptors, a.descriptors, o.ratio);
  std::vector<std::pair<int, int>> m;
  for (int i = 0; i < static_cast<int>(ab.size()); ++i)
    if (ab[i] >= 0 && (!o.cross_check || ba[ab[i]] == i)) m.emplace_back(i, ab[i]);
  if (static_cast<int>(m.size()) < std::max(8, o.min_inliers)) return {};
  std::vector<cv::Point2f> pa, pb;
  for (auto [i, j] : m) {
    pa.push_back(a.keypoints[i].pt);
    pb.push_back(b.keypoints[j].pt);
  }
  std::vector<unsigned char> mask;
  const cv::Mat F = cv::findFundamentalMat(pa, pb, cv::FM_RANSAC, o.ransac_px, 0.999, mask);
  if (F.empty() || mask.size() != m.size()) return {};
  std::vector<std::pair<int, int>> kept;
  for (size_t k = 0; k < m.size(); ++k)
    if (mask[k]) kept.push_back(m[k]);
  if (static_cast<int>(kept.size()) < o.min_inliers) return {};
  return kept;
}

// OpenCV 4.6's SIFT builds its pyramid from the image doubled by a centre-aligned linear
// resize (coarser octaves take every second pixel of it) and halves the coordinates found
// there, which puts every keypoint 0.25 px right of and below its feature (4.8 added
// enable_precise_upscale for this).
cv::Point2f unbiased(const cv::KeyPoint& k) { return k.pt - cv::Point2f(0.25f, 0.25f); }

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

FeatureTrackResult feature_tracks(const std::vector<cv::Mat>& grey, const std::vector<std::pair<int, int>>& pairs,
                                  const FeatureOptions& options) {
  const int n = static_cast<int>(grey.size());
  std::vector<Features> features(n);
  cv::parallel_for_(cv::Range(0, n), [&](const cv::Range& r) {
    auto sift = cv::SIFT::create(options.max_features, 3, options.contrast_threshold);
    for (int i = r.start; i < r.end; ++i)
      sift->detectAndCompute(grey[i], cv::noArray(), features[i].keypoints, features[i].descriptors);
  });

  std::vector<std::vector<std::pair<int, int>>> matches(pairs.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(pairs.size())), [&](const cv::Range& r) {
    for (int k = r.start; k < r.end; ++k)
      matches[k] = verified_matches(features[pairs[k].first], features[pairs[k].second], options);
  });

  FeatureTrackResult out;
  std::vector<int> offset(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    out.keypoints.push_back(static_cast<int>(features[i].keypoints.size()));
    offset[i + 1] = offset[i] + out.keypoints.back();
  }
  std::vector<int> parent(offset[n]);
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (matches[k].empty()) continue;
    ++out.pairs_verified;
    out.matches += static_cast<int>(matches[k].size());
    for (auto [i, j] : matches[k]) {
      const int x = find_root(parent, offset[pairs[k].first] + i);
      const int y = find_root(parent, offset[pairs[k].second] + j);
      if (x != y) parent[std::max(x, y)] = std::min(x, y);
    }
  }
  std::map<int, std::vector<int>> components;
  for (int g = 0; g < offset[n]; ++g) components[find_root(parent, g)].push_back(g);
  for (const auto& [root, members] : components) {
    if (members.size() < 2) continue;
    SfmTrack track;
    bool conflict = false;
    for (int g : members) {
      const int image = static_cast<int>(std::upper_bound(offset.begin(), offset.end(), g) - offset.begin()) - 1;
      const cv::KeyPoint& k = features[image].keypoints[g - offset[image]];
      const cv::Point2f p = unbiased(k);
      SfmObservation ob;
      ob.image = image;
      ob.xy = Eigen::Vector2d(p.x + 0.5, p.y + 0.5);  // OpenCV pixel index -> COLMAP convention
      const double r = options.full_weight_size / std::max(1e-3f, k.size);
      ob.weight = static_cast<float>(std::min(1.0, r * r));
      track.obs.push_back(ob);
    }
    std::sort(track.obs.begin(), track.obs.end(), [](const auto& a, const auto& b) { return a.image < b.image; });
    for (size_t k = 1; k < track.obs.size(); ++k) conflict |= track.obs[k].image == track.obs[k - 1].image;
    if (conflict) {
      ++out.conflicting_tracks;
      continue;
    }
    out.tracks.push_back(std::move(track));
  }
  return out;
}

}  // namespace prism3d::sfm
