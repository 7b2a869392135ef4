#pragma once
// The stages of one builtin SfM pass (docs/method.md): the view graph, the tracking options, the
// SIFT tracks added to the flow tracks, and the reconstructions, each of which returns a
// candidate model and whether it replaces the model before it.
#include <functional>
#include <opencv2/core.hpp>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/sfm/dense_tracks.hpp"
#include "core/sfm/focal_starts.hpp"
#include "core/sfm/incremental.hpp"
#include "core/sfm/init_options.hpp"
#include "core/sfm/sfm_state.hpp"
#include "core/sfm/working_images.hpp"

namespace prism3d::sfm {

struct ViewGraph {
  std::vector<std::pair<int, int>> edges;
  std::set<std::pair<int, int>> guessed;  // loop closures by similarity (a < b), to be confirmed
  // Sequential: the offset d of each pair (k, k + d) (a < b; across the end of a wrapped sequence too).
  std::map<std::pair<int, int>, int> sequence_offset;
};
ViewGraph builtin_view_graph(const std::vector<cv::Mat>& grey, const InitOptions::ViewGraphOptions& options);

// The dense tracking options at the working resolution (given blur paths scaled to it).
TrackingOptions builtin_tracking_options(const InitOptions& options, const WorkingImages& work);

// SIFT is matched only on the pairs whose flow was kept (consistent, and a guessed loop closure
// also confirmed by a triangle): RANSAC alone passes matches between look-alike views.
std::vector<std::pair<int, int>> feature_pairs(const TrackingResult& tracking);
// The SIFT tracks of those pairs, each observation weighted `weight` x a flow observation.
std::vector<SfmTrack> weighted_feature_tracks(const std::vector<cv::Mat>& grey,
                                              const std::vector<std::pair<int, int>>& pairs, double weight);

// A model a stage proposes, and whether the stage keeps it in place of the model it started from.
struct Candidate {
  SfmState state;
  IncrementalReport report;
  bool kept = true;
};

using StageLog = std::function<void(const std::string&)>;

// The first model: incremental reconstruction from `base` (camera, views, flow tracks) started
// from several focal lengths unless the focal is given or fixed, `threads` starts at a time.
Candidate initial_reconstruction(const SfmState& base, const IncrementalOptions& iopt, int threads,
                                 const InitOptions::ReconstructionOptions& options, FocalStartReport* passes);

// The features added to the model's points; where views are still unregistered, also all tracks
// triangulated afresh. Kept when it registers no fewer views.
Candidate feature_refit(const Candidate& model, const std::vector<SfmTrack>& flow_tracks,
                        const std::vector<SfmTrack>& features, const IncrementalOptions& iopt, int views,
                        const StageLog& log);

// The model refit with `tracks` (full-resolution flow plus the features). Kept when it registers
// more views, or as many with a mean error under max_error_ratio x the model's.
Candidate fine_refit(const Candidate& model, std::vector<SfmTrack> tracks, const IncrementalOptions& iopt,
                     double max_error_ratio);

}  // namespace prism3d::sfm
