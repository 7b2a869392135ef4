// The builtin dense-flow SfM: one pass through the stages (builtin_stages.hpp) at a working
// resolution, and the driver that retries smaller resolutions and runs the heavy-blur pass
// (heavy_blur_policy.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <numbers>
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

// One complete builtin reconstruction (tracking, focal starts, bundle adjustment, refits) at the
// working resolution whose longest side is max_side.
InitResult reconstruct_builtin(const std::vector<io::Image>& images, const std::vector<std::string>& names,
                               const InitOptions& options, int max_side, double presmooth) {
  InitResult result;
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
    const BlurPathEstimate e = estimate_blur_paths(work.grey, edges);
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
    base.camera.f = estimate_focal(base);
    timer.stage("focal", "estimated " + std::to_string(base.camera.f * 0.5 * (work.sx + work.sy)) +
                             " px (full resolution) from the essential matrices of the best pairs");
  }
  IncrementalOptions iopt;
  iopt.min_tri_angle_deg = recon.min_tri_angle_deg;
  iopt.bundle.refine_focal = recon.refine_focal;
  iopt.bundle.refine_distortion = recon.camera_model == math::CameraModel::kSimpleRadial;
  iopt.log = [&](const std::string& line) { timer.log(line); };
  FocalStartReport passes;
  Candidate model = initial_reconstruction(base, iopt, recon, &passes);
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
  if (options.refit.fine_flow) {
    // DIS stops at half resolution by default; the fine refit's flow runs down to full resolution.
    TrackingOptions fine = topt;
    fine.dis_finest_scale = 0;
    TrackingResult fine_tracks = track_dense(work.grey, edges, fine, graph.guessed, graph.sequence_offset);
    fine_tracks.tracks.insert(fine_tracks.tracks.end(), features.begin(), features.end());
    Candidate refit = fine_refit(model, std::move(fine_tracks.tracks), iopt, options.refit.fine_max_error_ratio);
    timer.stage("fine refit", std::string(refit.kept ? "kept" : "not kept") + ": " +
                                  std::to_string(refit.report.registered) + " images, mean error " +
                                  std::to_string(refit.report.mean_error_px) + " px vs " +
                                  std::to_string(model.report.mean_error_px) + " px");
    if (refit.kept) {
      model.state = std::move(refit.state);
      result.stats.fine_refit = true;
    }
  }

  result.model = to_colmap(model.state, work, names, W, H, recon.camera_model);
  fill_model_stats(result);
  result.stats.working_side_px = std::max(work.grey[0].cols, work.grey[0].rows);
  result.stats.seconds = timer.total();
  return result;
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
// missing, and the heavy-blur pass.
InitResult builtin_passes(const std::vector<io::Image>& images, const std::vector<std::string>& names,
                          const InitOptions& options) {
  cv::setNumThreads(init_threads(options));
  if (!options.quiet) log_line(LogLevel::kDebug, "[init] options: " + describe(options));
  const int n = static_cast<int>(images.size());
  const int image_side = std::max(images.front().width, images.front().height);
  const int full_side = std::min(options.flow.max_side, image_side);
  InitResult best;
  PassSummary summary;
  summary.views = n;
  summary.full_side_px = image_side;
  summary.presmooth_px = options.flow.presmooth_px;
  std::exception_ptr first_error;
  double seconds = 0;
  bool wide_steps = false;  // in any pass
  // A pass's model replaces the best so far as replaces_best() says.
  auto attempt = [&](int side, double sigma, bool on_tie, const InitOptions& o) {
    try {
      InitResult r = reconstruct_builtin(images, names, o, side, sigma);
      seconds += r.stats.seconds;
      wide_steps = wide_steps || r.stats.wide_steps;
      if (replaces_best(r.stats.registered_images, summary, on_tie)) {
        best = std::move(r);
        summary.have_model = true;
        summary.registered = best.stats.registered_images;
        summary.mean_error_px = best.stats.mean_reprojection_error_px;
        summary.working_side_px = best.stats.working_side_px;
        summary.presmooth_px = sigma;
      }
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
    attempt(side, sigma, false, options);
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
  best.stats.seconds = seconds;
  best.stats.presmooth_px = summary.presmooth_px;
  best.stats.wide_steps = best.stats.wide_steps || wide_steps;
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
  InitResult all = builtin_passes(images, names, options);
  if (!all.stats.wide_steps || options.flow.drop_wide_steps) return all;
  if (!options.quiet) log_line(LogLevel::kInfo, "[init] views far apart: again pairing only neighbouring views");
  InitOptions near = options;
  near.flow.drop_wide_steps = true;
  InitResult neighbours;
  try {
    neighbours = builtin_passes(images, names, near);
  } catch (const Error& e) {
    if (!options.quiet) logf(LogLevel::kInfo, "[init] neighbouring views only: %s", e.what());
    return all;
  }
  const double disagreement = max_rotation_disagreement_deg(all.model, neighbours.model);
  const bool keep =
      neighbours.stats.registered_images >= all.stats.registered_images && disagreement > kWideStepDisagreementDeg;
  if (!options.quiet)
    logf(LogLevel::kInfo, "[init] the two models' rotations disagree by up to %.2f deg: %s kept", disagreement,
         keep ? "neighbouring views only" : "all pairs");
  InitResult& kept = keep ? neighbours : all;
  kept.stats.seconds = all.stats.seconds + neighbours.stats.seconds;
  return kept;
}

}  // namespace prism3d::sfm
