#include "core/sfm/builtin_stages.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/sfm/feature_tracks.hpp"
#include "core/sfm/view_graph.hpp"

namespace prism3d::sfm {
namespace {

// A refit refines a model; one whose focal length moved by more than this factor ran into the
// degenerate far-away solution and is not kept (docs/benchmarks.md).
constexpr double kMaxRefitFocalChange = 1.5;
bool focal_kept(const SfmState& model, const SfmState& refit) {
  return focal_within(model.camera.f, refit.camera.f, kMaxRefitFocalChange);
}

// Views the fine refit still cannot register under the majority rule get a PnP that agrees with
// 40 % of their matches: only in the last refit, where a finished model has placed the others.
constexpr double kLastRefitPnpInlierRatio = 0.4;

}  // namespace

ViewGraph builtin_view_graph(const std::vector<cv::Mat>& grey, const InitOptions::ViewGraphOptions& options) {
  ViewGraph g;
  const int n = static_cast<int>(grey.size());
  const cv::Mat similarity = thumbnail_similarity(grey);
  if (options.mode == ViewGraphMode::kSequential) {
    // Name order, plus the most similar views elsewhere in the sequence (loop closures: a path
    // around a scene comes back to where it started).
    g.edges = sequential_pairs(n, options.sequence_offsets, options.sequence_wrap);
    std::set<std::pair<int, int>> in_order;
    for (auto [a, b] : g.edges) {
      in_order.insert({std::min(a, b), std::max(a, b)});
      const int d = std::abs(a - b);
      g.sequence_offset[{std::min(a, b), std::max(a, b)}] = std::min(d, n - d);
    }
    const auto extra = similarity_pairs(similarity, options.sequence_extra_neighbours, false, options.min_similarity);
    for (auto [a, b] : extra)
      if (!in_order.count({std::min(a, b), std::max(a, b)})) g.guessed.insert({std::min(a, b), std::max(a, b)});
    g.edges.insert(g.edges.end(), extra.begin(), extra.end());
    std::sort(g.edges.begin(), g.edges.end());
    g.edges.erase(std::unique(g.edges.begin(), g.edges.end()), g.edges.end());
  } else {
    g.edges = similarity_pairs(similarity, options.unordered_neighbours);
  }
  return g;
}

std::vector<std::pair<int, int>> feature_pairs(const TrackingResult& tracking) {
  std::set<std::pair<int, int>> pairs;
  for (const auto& p : tracking.pairs)
    if (p.kept) pairs.insert({std::min(p.a, p.b), std::max(p.a, p.b)});
  return {pairs.begin(), pairs.end()};
}

// Fine-scale feature observations are more precise than flow observations, whose errors the blur
// pulls one way per image (docs/benchmarks.md); coarse keypoints already weigh less
// (FeatureOptions::full_weight_size).
std::vector<SfmTrack> weighted_feature_tracks(const std::vector<cv::Mat>& grey,
                                              const std::vector<std::pair<int, int>>& pairs, double weight) {
  std::vector<SfmTrack> tracks = feature_tracks(grey, pairs).tracks;
  for (auto& t : tracks)
    for (auto& o : t.obs) o.weight *= static_cast<float>(weight);
  return tracks;
}

TrackingOptions builtin_tracking_options(const InitOptions& options, const WorkingImages& work) {
  TrackingOptions t;
  const auto& flow = options.flow;
  if (!flow.blur_paths.empty()) {
    if (flow.blur_paths.size() != work.grey.size())
      throw Error("builtin SfM: " + std::to_string(flow.blur_paths.size()) + " blur paths for " +
                  std::to_string(work.grey.size()) + " images");
    const float s = static_cast<float>(2.0 / (work.sx + work.sy));
    for (BlurPath p : flow.blur_paths) {
      for (auto& d : p) d *= s;
      p = centred(std::move(p));
      // The blur kernel is (2 * reach + 3)^2 px: a path beyond the image means nothing and would
      // ask for an enormous kernel.
      const size_t k = t.blur_paths.size();
      const int side = std::max(work.grey[k].cols, work.grey[k].rows);
      float reach = 0;
      for (const auto& d : p) reach = std::max({reach, std::abs(d.x), std::abs(d.y)});
      if (reach > side)
        throw Error("builtin SfM: the blur path of image " + std::to_string(k) + " reaches " +
                    std::to_string(static_cast<long long>(std::ceil(reach))) +
                    " working px from its centre, beyond the " + std::to_string(side) + " px image");
      t.blur_paths.push_back(std::move(p));
    }
  }
  t.query_frames = flow.query_frames;
  t.grid_spacing = flow.grid_spacing;
  t.fb_threshold = flow.fb_threshold_px;
  t.drop_wide_steps = flow.drop_wide_steps;
  t.dis_preset = flow.dis_preset;
  t.threads = init_threads(options);
  return t;
}

Candidate initial_reconstruction(const SfmState& base, const IncrementalOptions& iopt, int threads,
                                 const InitOptions::ReconstructionOptions& options, FocalStartReport* passes) {
  // A given focal length is trusted as it is; an estimated one is only a starting point.
  FocalStartOptions starts;
  starts.threads = threads;
  if (options.focal_px > 0 || !options.refine_focal) {
    starts.factors = {1.0};
    starts.retry_refined = false;
  }
  Candidate c;
  c.state = reconstruct_from_focal_starts(base, iopt, starts, passes);
  c.report = passes->best;
  return c;
}

// The features only refine the model the flow tracks made: in the incremental stage they change
// which pair starts it and which views PnP takes, while from finished poses the reprojection
// filter sheds their few wrong matches (docs/benchmarks.md).
Candidate feature_refit(const Candidate& model, const std::vector<SfmTrack>& flow_tracks,
                        const std::vector<SfmTrack>& features, const IncrementalOptions& iopt, int views,
                        const StageLog& log) {
  Candidate refit;
  refit.state = model.state;
  refit.report = extend_with_tracks(refit.state, features, iopt);
  if (!focal_kept(model.state, refit.state)) refit.report.registered = -1;
  if (refit.report.registered < views) {
    SfmState afresh = model.state;
    std::vector<SfmTrack> tracks = flow_tracks;
    tracks.insert(tracks.end(), features.begin(), features.end());
    const IncrementalReport ra = refit_with_tracks(afresh, std::move(tracks), iopt);
    const bool sane = focal_kept(model.state, afresh);
    log("feature refit: " + std::to_string(refit.report.registered) + " views with the model's points, " +
        std::to_string(ra.registered) + " with all tracks triangulated afresh" +
        (sane ? "" : " (focal ran away: not kept)"));
    if (sane && ra.registered > refit.report.registered) refit.state = std::move(afresh), refit.report = ra;
  }
  refit.kept = refit.report.registered >= model.report.registered;  // it never gives up a registered view
  return refit;
}

// Full-resolution flow is more precise at light blur and noisier under heavy blur, where it
// starts the incremental stage in wrong minima: so it only refits the finished model, kept when
// it explains its tracks clearly better (docs/benchmarks.md).
Candidate fine_refit(const Candidate& model, std::vector<SfmTrack> tracks, const IncrementalOptions& iopt,
                     double max_error_ratio) {
  Candidate refit;
  refit.state = model.state;
  IncrementalOptions last = iopt;
  last.last_resort_pnp_inlier_ratio = kLastRefitPnpInlierRatio;
  refit.report = refit_with_tracks(refit.state, std::move(tracks), last);
  const IncrementalReport& r = refit.report;
  const IncrementalReport& rep = model.report;
  const bool sane = r.observations > 0 && focal_kept(model.state, refit.state);
  refit.kept = sane && (r.registered > rep.registered ||
                        (r.registered == rep.registered && r.mean_error_px < max_error_ratio * rep.mean_error_px));
  return refit;
}

}  // namespace prism3d::sfm
