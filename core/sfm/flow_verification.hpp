#pragma once
// Loop (triangle) verification of pairwise flows: on periodic texture (tiles, bricks, a checker
// floor) a wide-baseline pair can lock onto the wrong period and still be forward-backward and
// epipolar consistent. Such a flow disagrees with the composition of two correct flows through
// a third view, so each edge is scored by the agreement of the triangles it belongs to, and the
// worst edge is removed while it scores below a threshold.
#include <map>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

namespace prism3d::sfm {

struct TriangleCheckOptions {
  double agree_px = 2.0;   // direct and composed positions closer than this agree
  double min_score = 0.5;  // edges whose triangles agree less often are removed
  int min_samples = 20;    // triangles with fewer jointly valid samples say nothing
  double fb_px = 1.0;      // FB error a sample needs on every flow used
};

struct EdgeVerdict {
  int a = 0, b = 0;
  double score = -1;  // mean triangle agreement (-1: in no informative triangle)
  bool kept = true;
};

// flows: (from, to) -> CV_16SC2 packed flow (PairFlow), both directions of every edge.
std::vector<EdgeVerdict> verify_by_triangles(const std::map<std::pair<int, int>, cv::Mat>& flows,
                                             const std::vector<std::pair<int, int>>& edges,
                                             const TriangleCheckOptions& options = {});

}  // namespace prism3d::sfm
