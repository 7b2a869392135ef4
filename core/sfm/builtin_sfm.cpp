// The builtin dense-flow SfM: one pass through the stages (builtin_stages.hpp) at a working
// resolution, and the driver that retries smaller resolutions and runs the heavy-blur pass
// (heavy_blur_policy.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <numbers>
#include <optional>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <opencv2/core.hpp>

#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "core/sfm/blur_path_estimation.hpp"
#include "core/sfm/builtin_stages.hpp"
#include "core/sfm/focal_starts.hpp"
#include "core/sfm/geometry.hpp"
#include "core/sfm/heavy_blur_policy.hpp"
#include "core/sfm/initialize.hpp"
#include "core/sfm/model_conversion.hpp"
#include "core/sfm/stage_timer.hpp"

namespace prism3d::sfm {
namespace {

// One pass's model before the fine refit, and what the fine refit needs to run on it: the
// passes are compared on their first models, and only the model kept is refit (docs/method.md).
struct BuiltinPass {
  InitResult result;  // the model and its statistics, without the fine refit
  Candidate model;    // at the working resolution
  WorkingImages work;
  ViewGraph graph;
  TrackingOptions tracking;
  std::vector<SfmTrack> features;
  IncrementalOptions iopt;    // without its log, which was the pass's
  int width = 0, height = 0;  // full resolution
  bool refit_done = false;    // the fine refit already ran on it
};

// One builtin reconstruction up to its fine refit (tracking, focal starts, bundle adjustment,
// feature refit) at the working resolution whose longest side is max_side.
BuiltinPass reconstruct_builtin(const std::vector<io::Image>& images, const std::vector<std::string>& names,
                                const InitOptions& options, int max_side, double presmooth) {
  BuiltinPass pass;
  InitResult& result = pass.result;
  result.stats.method = "builtin";
  result.stats.total_images = static_cast<int>(images.size());
  StageTimer timer(result.stats.timings, options.quiet);
  const int W = images.front().width, H = images.front().height;
  const WorkingImages work = to_working(images, max_side, presmooth);
  timer.stage("prepare", std::to_string(images.size()) + " images at " + std::to_string(work.grey[0].cols) + "x" +
                             std::to_string(work.grey[0].rows) + ", low-passed by sigma " + std::to_string(presmooth) +
                             " px");

  const int n = static_cast<int>(images.size());
  const ViewGraph graph = builtin_view_graph(work.grey, options.view_graph);
  const auto& edges = graph.edges;
  timer.stage("view graph", std::to_string(edges.size()) + " pairs");
  TrackingOptions topt = builtin_tracking_options(options, work);
  if (options.flow.estimate_blur_paths && topt.blur_paths.empty()) {
    BlurPathEstimationOptions bopt;
    bopt.threads = init_threads(options);
    const BlurPathEstimate e = estimate_blur_paths(work.grey, edges, bopt);
    topt.blur_paths = e.paths;
    timer.stage("blur paths", "estimated for " + std::to_string(n) + " views, cost " + std::to_string(e.cost_start) +
                                  " -> " + std::to_string(e.cost_end));
  }
  result.stats.blur_paths = !topt.blur_paths.empty();
  TrackingResult tracking = track_dense(work.grey, edges, topt, graph.guessed, graph.sequence_offset);
  result.stats.tracks = static_cast<int>(tracking.tracks.size());
  result.stats.wide_steps = tracking.wide_steps;
  result.stats.neighbours_only = tracking.wide_steps && topt.drop_wide_steps;
  result.stats.mean_fb_error_px = tracking.mean_fb_error;
  if (!options.quiet) {
    std::string line = "pair consistency:";
    char buf[48];
    for (const auto& p : tracking.pairs) {
      std::snprintf(buf, sizeof buf, " %d-%d:%.2f/%.2f%s", p.a, p.b, p.consistent_fraction, p.triangle_score,
                    p.kept ? "" : "x");
      line += buf;
    }
    timer.log(line);
    if (tracking.wide_steps)
      timer.log(std::string("views far apart (pairs of offset 2 far less consistent than neighbours)") +
                (topt.drop_wide_steps ? ": only neighbouring views and confirmed loop closures are paired" : ""));
    for (int v : tracking.unrelated_views)
      timer.log("view " + names[v] + " left out: its best pair is under " +
                std::to_string(topt.min_view_consistency_ratio) + " x the consistency of the median view's");
  }
  timer.stage("tracking", std::to_string(edges.size()) + " pairs, " + std::to_string(tracking.flows) + " flows, " +
                              std::to_string(tracking.tracks.size()) + " tracks, mean FB error " +
                              std::to_string(tracking.mean_fb_error) + " px");

  std::vector<SfmTrack> features;
  if (options.features.enabled) {
    const auto pairs = feature_pairs(tracking);
    features = weighted_feature_tracks(work.grey, pairs, options.features.weight);
    result.stats.feature_tracks = static_cast<int>(features.size());
    timer.stage("features",
                std::to_string(features.size()) + " SIFT tracks from " + std::to_string(pairs.size()) + " pairs");
  }

  const auto& recon = options.reconstruction;
  SfmState base;
  base.camera.width = work.grey[0].cols;
  base.camera.height = work.grey[0].rows;
  base.camera.cx = base.camera.width / 2.0;
  base.camera.cy = base.camera.height / 2.0;
  const double focal_full = recon.focal_px > 0 ? recon.focal_px : 1.2 * std::max(W, H);
  base.camera.f = focal_full / (0.5 * (work.sx + work.sy));
  base.poses.resize(n);
  const std::vector<SfmTrack> flow_tracks = features.empty() ? std::vector<SfmTrack>{} : tracking.tracks;
  base.tracks = std::move(tracking.tracks);

  if (recon.focal_px <= 0) {
    base.camera.f = estimate_focal(base, 6, 0.5, init_threads(options));
    timer.stage("focal", "estimated " + std::to_string(base.camera.f * 0.5 * (work.sx + work.sy)) +
                             " px (full resolution) from the essential matrices of the best pairs");
  }
  IncrementalOptions iopt;
  iopt.min_tri_angle_deg = recon.min_tri_angle_deg;
  iopt.bundle.refine_focal = recon.refine_focal;
  iopt.bundle.refine_distortion = recon.camera_model == math::CameraModel::kSimpleRadial;
  iopt.log = [&](const std::string& line) { timer.log(line); };
  FocalStartReport passes;
  Candidate model = initial_reconstruction(base, iopt, init_threads(options), recon, &passes);
  if (passes.passes > 1)
    timer.log("kept the model started from focal " + std::to_string(passes.start_focal * 0.5 * (work.sx + work.sy)) +
              " px (full resolution) of " + std::to_string(passes.passes) + " starts");
  timer.stage("reconstruction", std::to_string(model.report.registered) + "/" + std::to_string(n) + " images, " +
                                    std::to_string(model.report.points) + " points, mean error " +
                                    std::to_string(model.report.mean_error_px) + " px (working resolution)");
  if (!features.empty()) {
    Candidate refit = feature_refit(model, flow_tracks, features, iopt, n, iopt.log);
    const IncrementalReport& r = refit.report;
    timer.stage("feature refit", std::string(refit.kept ? "" : "not kept: ") + std::to_string(r.registered) +
                                     " images, " + std::to_string(r.points) + " points, mean error " +
                                     std::to_string(r.mean_error_px) + " px");
    if (refit.kept) model = std::move(refit);
  }
  result.model = to_colmap(model.state, work, names, W, H, recon.camera_model);
  fill_model_stats(result);
  result.stats.working_side_px = std::max(work.grey[0].cols, work.grey[0].rows);
  result.stats.seconds = timer.total();
  pass.model = std::move(model);
  pass.work = work;
  pass.graph = graph;
  pass.tracking = std::move(topt);
  pass.features = std::move(features);
  pass.iopt = iopt;
  pass.iopt.log = nullptr;
  pass.width = W;
  pass.height = H;
  return pass;
}

// The pass's model refit with full-resolution flow tracks where that explains them better.
void fine_refit_pass(BuiltinPass& pass, const std::vector<std::string>& names, const InitOptions& options) {
  if (pass.refit_done || !options.refit.fine_flow) return;
  pass.refit_done = true;
  InitResult& result = pass.result;
  StageTimer timer(result.stats.timings, options.quiet);
  // DIS stops at half resolution by default; the fine refit's flow runs down to full resolution.
  TrackingOptions fine = pass.tracking;
  fine.dis_finest_scale = 0;
  TrackingResult fine_tracks =
      track_dense(pass.work.grey, pass.graph.edges, fine, pass.graph.guessed, pass.graph.sequence_offset);
  fine_tracks.tracks.insert(fine_tracks.tracks.end(), pass.features.begin(), pass.features.end());
  IncrementalOptions iopt = pass.iopt;
  iopt.log = [&](const std::string& line) { timer.log(line); };
  const Candidate& model = pass.model;
  Candidate refit = fine_refit(model, std::move(fine_tracks.tracks), iopt, options.refit.fine_max_error_ratio);
  timer.stage("fine refit", std::string(refit.kept ? "kept" : "not kept") + ": " +
                                std::to_string(refit.report.registered) + " images, mean error " +
                                std::to_string(refit.report.mean_error_px) + " px vs " +
                                std::to_string(model.report.mean_error_px) + " px");
  if (refit.kept) {
    result.model =
        to_colmap(refit.state, pass.work, names, pass.width, pass.height, options.reconstruction.camera_model);
    fill_model_stats(result);
    result.stats.fine_refit = true;
  }
  result.stats.seconds += timer.total();
}

// The kept pass's result, refit.
InitResult finish_builtin(BuiltinPass pass, const std::vector<std::string>& names, const InitOptions& options) {
  fine_refit_pass(pass, names, options);
  return std::move(pass.result);
}

// What the builtin SfM's first stages see, for the track benchmarks: its working images and view graph.
struct TrackingInputs {
  WorkingImages work;
  ViewGraph graph;
};

TrackingInputs tracking_inputs(const std::vector<io::Image>& images, const InitOptions& options) {
  options.Check();
  if (images.size() < 2) throw Error("builtin SfM: needs at least 2 images, got " + std::to_string(images.size()));
  cv::setNumThreads(init_threads(options));
  TrackingInputs in;
  in.work = to_working(images, std::min(options.flow.max_side, std::max(images[0].width, images[0].height)),
                       options.flow.presmooth_px);
  in.graph = builtin_view_graph(in.work.grey, options.view_graph);
  return in;
}

BuiltinTracks at_working_resolution(std::vector<SfmTrack> tracks, const WorkingImages& work) {
  return {std::move(tracks), work.grey[0].cols, work.grey[0].rows, work.sx, work.sy};
}

}  // namespace

BuiltinTracks builtin_tracks(const std::vector<io::Image>& images, const InitOptions& options,
                             bool full_resolution_flow) {
  const TrackingInputs in = tracking_inputs(images, options);
  TrackingOptions t = builtin_tracking_options(options, in.work);
  if (full_resolution_flow) t.dis_finest_scale = 0;
  return at_working_resolution(
      track_dense(in.work.grey, in.graph.edges, t, in.graph.guessed, in.graph.sequence_offset).tracks, in.work);
}

BuiltinTracks builtin_feature_tracks(const std::vector<io::Image>& images, const InitOptions& options) {
  const TrackingInputs in = tracking_inputs(images, options);
  const TrackingResult flow = track_dense(in.work.grey, in.graph.edges, builtin_tracking_options(options, in.work),
                                          in.graph.guessed, in.graph.sequence_offset);
  return at_working_resolution(weighted_feature_tracks(in.work.grey, feature_pairs(flow), options.features.weight),
                               in.work);
}

namespace {

// The passes of the builtin SfM: the full working resolution, smaller ones while views are
// missing, and the heavy-blur pass. The best pass is returned before its fine refit. `first`:
// the first pass (full working side, options.flow.presmooth_px), already run.
BuiltinPass builtin_passes(const std::vector<io::Image>& images, const std::vector<std::string>& names,
                           const InitOptions& options, std::optional<BuiltinPass> first = std::nullopt) {
  cv::setNumThreads(init_threads(options));
  if (!options.quiet) log_line(LogLevel::kDebug, "[init] options: " + describe(options));
  const int n = static_cast<int>(images.size());
  const int image_side = std::max(images.front().width, images.front().height);
  const int full_side = std::min(options.flow.max_side, image_side);
  BuiltinPass best;
  PassSummary summary;
  summary.views = n;
  summary.full_side_px = image_side;
  summary.presmooth_px = options.flow.presmooth_px;
  std::exception_ptr first_error;
  double seconds = 0;
  bool wide_steps = false;  // in any pass
  // A pass's model replaces the best so far as replaces_best() says.
  auto consider = [&](BuiltinPass r, double sigma, bool on_tie, const InitOptions& o) {
    // The fine refit can register views, and views missing decide the retries: such a pass is
    // refit at once; the others only if they are kept.
    if (r.result.stats.registered_images < n) fine_refit_pass(r, names, o);
    const InitStats& stats = r.result.stats;
    seconds += stats.seconds;
    wide_steps = wide_steps || stats.wide_steps;
    if (replaces_best(stats.registered_images, summary, on_tie)) {
      summary.have_model = true;
      summary.registered = stats.registered_images;
      summary.mean_error_px = stats.mean_reprojection_error_px;
      summary.working_side_px = stats.working_side_px;
      summary.presmooth_px = sigma;
      best = std::move(r);
    }
  };
  auto attempt = [&](int side, double sigma, bool on_tie, const InitOptions& o) {
    try {
      consider(reconstruct_builtin(images, names, o, side, sigma), sigma, on_tie, o);
    } catch (const Error& e) {
      if (!first_error) first_error = std::current_exception();
      if (!options.quiet) logf(LogLevel::kInfo, "[init] working side %d px: %s", side, e.what());
    }
  };
  // A smaller working resolution (the blur shrinks with it) can register a view the full one
  // cannot; at light blur the full resolution is the more accurate, so a smaller one only
  // replaces it by registering more views (docs/benchmarks.md).
  const auto& retries = options.retries;
  auto with_retries = [&](double sigma) {
    int side = full_side;
    if (first) {
      consider(std::move(*first), sigma, false, options);
      first.reset();
    } else {
      attempt(side, sigma, false, options);
    }
    for (int k = 0; k < retries.resolutions && (!summary.have_model || summary.registered < n); ++k) {
      side = static_cast<int>(std::lround(side * retries.side_factor));
      if (side < retries.min_side) break;
      if (!options.quiet)
        logf(LogLevel::kInfo, "[init] %d/%d views registered: again at working side %d px",
             summary.have_model ? summary.registered : 0, n, side);
      attempt(side, sigma, false, options);
    }
  };
  with_retries(summary.presmooth_px);

  const HeavyBlurDecision heavy = heavy_blur_policy(summary, options);
  if (heavy.action != HeavyBlurAction::kNone) {
    if (!options.quiet) {
      char head[160];
      if (heavy.heavy)
        std::snprintf(head, sizeof head,
                      "[init] mean reprojection error %.3f px (working resolution) > %.3f: heavy blur, ",
                      heavy.working_error_px, options.heavy_blur.error_px);
      else
        std::snprintf(head, sizeof head, "[init] %d/%d views registered: ", summary.have_model ? summary.registered : 0,
                      n);
      char tail[96];
      if (heavy.action == HeavyBlurAction::kBlurPaths)
        std::snprintf(tail, sizeof tail, "again with estimated blur paths and blur-equalised flow");
      else
        std::snprintf(tail, sizeof tail, "again with the images low-passed by sigma %.2f px",
                      options.heavy_blur.presmooth_px);
      log_line(LogLevel::kInfo, std::string(head) + tail);
    }
    switch (heavy.action) {
      case HeavyBlurAction::kBlurPaths: {
        InitOptions po = options;
        po.flow.estimate_blur_paths = true;
        attempt(summary.working_side_px, summary.presmooth_px, heavy.keep_on_tie, po);
        break;
      }
      case HeavyBlurAction::kPresmooth:
        attempt(summary.working_side_px, options.heavy_blur.presmooth_px, heavy.keep_on_tie, options);
        break;
      case HeavyBlurAction::kPresmoothRetries:  // nothing to lose: the resolution retries again, at the heavy sigma
        with_retries(options.heavy_blur.presmooth_px);
        break;
      case HeavyBlurAction::kNone: break;
    }
  }
  if (!summary.have_model) std::rethrow_exception(first_error);
  best.result.stats.seconds = seconds;
  best.result.stats.presmooth_px = summary.presmooth_px;
  best.result.stats.wide_steps = best.result.stats.wide_steps || wide_steps;
  return best;
}

// Largest angle (degrees) between the camera rotations of two models of the same images, over
// the images both registered, after the rotation between their frames (the chordal mean).
double max_rotation_disagreement_deg(const io::ColmapModel& a, const io::ColmapModel& b) {
  std::map<std::string, Eigen::Matrix3d> ra;
  auto rotation = [](const io::ColmapImage& im) {  // world -> camera
    return Eigen::Quaterniond(im.qvec[0], im.qvec[1], im.qvec[2], im.qvec[3]).normalized().toRotationMatrix();
  };
  for (const auto& [id, im] : a.images) ra[im.name] = rotation(im);
  std::vector<Eigen::Matrix3d> rel;  // R_a^T R_b: b's world to a's, one per common image
  for (const auto& [id, im] : b.images)
    if (const auto it = ra.find(im.name); it != ra.end()) rel.push_back(it->second.transpose() * rotation(im));
  if (rel.empty()) return 180.0;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const auto& r : rel) sum += r;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d mean = svd.matrixU() * D * svd.matrixV().transpose();
  double worst = 0;
  for (const auto& r : rel)
    worst = std::max(worst, Eigen::AngleAxisd(r * mean.transpose()).angle() * 180.0 / std::numbers::pi);
  return worst;
}

// Two models of wide-step views whose rotations disagree by more than this (degrees): the one
// from all pairs is out of shape (docs/benchmarks.md).
constexpr double kWideStepDisagreementDeg = 15.0;

}  // namespace

// Around an object in wide steps (an orbit of 18 degrees per view) the longer baselines help
// where their flow is right and make wrong models where it locks onto the checker floor's
// periods. So where the views are far apart the reconstruction runs again pairing neighbouring
// views only; where the two models disagree by more than a few degrees, the one from all pairs
// is out of shape and the neighbours' is kept.
InitResult initialize_builtin(const std::vector<io::Image>& images, const std::vector<std::string>& names,
                              const InitOptions& options) {
  options.Check();
  if (images.size() < 2) throw Error("builtin SfM: needs at least 2 images, got " + std::to_string(images.size()));
  if (names.size() != images.size()) throw Error("builtin SfM: one name per image expected");
  BuiltinPass all = builtin_passes(images, names, options);
  if (!all.result.stats.wide_steps || options.flow.drop_wide_steps)
    return finish_builtin(std::move(all), names, options);
  if (!options.quiet) log_line(LogLevel::kInfo, "[init] views far apart: again pairing only neighbouring views");
  InitOptions near = options;
  near.flow.drop_wide_steps = true;
  // The neighbours' first pass already tells a model out of shape from a right one: where it
  // places at least half the views the all-pairs model placed and agrees with it, the further
  // passes would only refine a model that is then not kept (docs/method.md).
  std::optional<BuiltinPass> probe;
  try {
    const int full_side = std::min(near.flow.max_side, std::max(images.front().width, images.front().height));
    probe = reconstruct_builtin(images, names, near, full_side, near.flow.presmooth_px);
  } catch (const Error& e) {
    if (!options.quiet) logf(LogLevel::kInfo, "[init] neighbouring views only, first pass: %s", e.what());
  }
  if (probe) {
    const InitResult &a = all.result, &p = probe->result;
    const double disagreement = max_rotation_disagreement_deg(a.model, p.model);
    if (2 * p.stats.registered_images >= a.stats.registered_images && disagreement <= kWideStepDisagreementDeg) {
      if (!options.quiet)
        logf(LogLevel::kInfo,
             "[init] neighbouring views only, first pass: %d/%d views, rotations within %.2f deg of the all-pairs "
             "model's: all pairs kept",
             p.stats.registered_images, static_cast<int>(images.size()), disagreement);
      all.result.stats.seconds += p.stats.seconds;
      return finish_builtin(std::move(all), names, options);
    }
  }
  BuiltinPass neighbours;
  try {
    neighbours = builtin_passes(images, names, near, std::move(probe));
  } catch (const Error& e) {
    if (!options.quiet) logf(LogLevel::kInfo, "[init] neighbouring views only: %s", e.what());
    return finish_builtin(std::move(all), names, options);
  }
  const InitResult &a = all.result, &b = neighbours.result;
  const double disagreement = max_rotation_disagreement_deg(a.model, b.model);
  const bool keep = b.stats.registered_images >= a.stats.registered_images && disagreement > kWideStepDisagreementDeg;
  if (!options.quiet)
    logf(LogLevel::kInfo, "[init] the two models' rotations disagree by up to %.2f deg: %s kept", disagreement,
         keep ? "neighbouring views only" : "all pairs");
  const double seconds = a.stats.seconds + b.stats.seconds;
  BuiltinPass& kept = keep ? neighbours : all;
  kept.result.stats.seconds = seconds;
  return finish_builtin(std::move(kept), names, options);
}

}  // namespace prism3d::sfm
