#pragma once
// Multi-frame tracks from dense optical flow (DIS) instead of corners: blur removes corners but
// keeps the low-frequency structure that flow follows. Query points on a grid of a few query
// frames are carried along the edges of a view graph; forward-backward consistency of every hop
// is the per-observation confidence (the role of VGGSfM's track variance).
#include <opencv2/core.hpp>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "core/sfm/cross_blur.hpp"
#include "core/sfm/flow_verification.hpp"
#include "core/sfm/sfm_state.hpp"

namespace prism3d::sfm {

struct TrackingOptions {
  int query_frames = 0;                 // spread over the images in order; 0: every image (cells that
                                        // earlier query frames' tracks cover are not seeded again)
  int grid_spacing = 10;                // px at working resolution
  double fb_threshold = 1.0;            // px; larger forward-backward error drops the observation
  double min_cell_gradient = 1.5;       // grey levels/px (0..255 scale): textureless cells are skipped
  double relative_cell_gradient = 0.2;  // ... and cells below this fraction of the median cell
  int dis_preset = 2;                   // cv::DISOpticalFlow preset: 0 ultrafast, 1 fast, 2 medium (fast drifts on
                                        // strongly foreshortened surfaces such as floors)
  int dis_finest_scale = -1;            // finest pyramid level DIS computes (0: full resolution; -1: the preset's)
  int threads = 1;  // pairs whose flow is computed at a time (the tracks are the same for any count)
  int min_track_length = 2;
  double min_consistent_fraction = 0.08;     // pairs with fewer FB-consistent pixels are dropped
  double min_view_consistency_ratio = 0.45;  // a view whose best pair is below this x the median
                                             // view's best pair is left out (unrelated image)
  TriangleCheckOptions triangles;            // loop verification of the remaining pairs
  // A sequence's views are far apart (wide steps) when its offset-2 pairs' median consistent
  // fraction is under this x the offset-1 pairs' (0: never). 18 degrees per view around an object
  // on a checker floor: 0.26-0.37; room and forward paths: 0.56-0.97 (docs/benchmarks.md).
  double min_wide_step_ratio = 0.45;
  bool drop_wide_steps = false;  // then pair only neighbours (offset 1) and confirmed loop closures
  // One per image (px at working resolution), or empty: each pair's flow is computed between
  // the two images each blurred along the other's path (core/sfm/cross_blur.hpp).
  std::vector<BlurPath> blur_paths;
};

struct PairReport {
  int a = 0, b = 0;
  double consistent_fraction = 0;  // of a's pixels with FB error <= 1 px
  double triangle_score = -1;      // mean agreement of its flow triangles (-1: none)
  bool kept = false;               // used for tracking
  bool wide_step = false;          // left out (drop_wide_steps): beyond the next view of a wide-step sequence
};

struct TrackingResult {
  std::vector<SfmTrack> tracks;      // pixel coords in COLMAP convention at working resolution
  int flows = 0;                     // flow fields kept (two per edge)
  std::vector<PairReport> pairs;     // every edge tried, in order
  double mean_fb_error = 0;          // over kept observations
  std::vector<int> unrelated_views;  // views left out: their best pair is far below the others'
  bool wide_steps = false;           // the sequence's views are far apart (TrackingOptions::min_wide_step_ratio)
};

// grey: 8-bit single-channel images of one size (working resolution). edges: undirected image
// pairs along which flow is computed; tracks can cross several edges. guessed: those of the
// edges (a < b) that are only guesses (loop closures by image similarity): they are kept only
// when a triangle of flows confirms them, since a scene seen from opposite sides (an orbit
// around an object on a checker floor before a brick wall) looks alike and flows consistently.
// sequence_offset: for a sequence, the offset d of its pairs (k, k + d) (a < b), to tell wide steps
// (TrackingResult::wide_steps) and, with options.drop_wide_steps, leave every pair of offset 2 or
// more out.
TrackingResult track_dense(const std::vector<cv::Mat>& grey, const std::vector<std::pair<int, int>>& edges,
                           const TrackingOptions& options, const std::set<std::pair<int, int>>& guessed = {},
                           const std::map<std::pair<int, int>, int>& sequence_offset = {});

// True when the median consistent fraction of the pairs of offset 2 (offset: pair (a < b) -> its
// sequence offset) is under ratio x that of the pairs of offset 1; false when either is missing.
bool wide_sequence_steps(const std::vector<PairReport>& pairs, const std::map<std::pair<int, int>, int>& offset,
                         double ratio);

// Forward-backward error of a flow pair at point p (px, OpenCV pixel-index convention); +inf when
// p + forward(p) leaves the image.
double forward_backward_error(const cv::Mat& forward, const cv::Mat& backward, const cv::Point2f& p,
                              cv::Point2f* moved = nullptr);

}  // namespace prism3d::sfm
