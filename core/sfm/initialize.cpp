// Dispatch of the initialization methods and the builtin dense-flow SfM driver.
#include "core/sfm/initialize.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/common/error.hpp"
#include "core/io/scene.hpp"
#include "core/math/so3.hpp"
#include "core/sfm/blur_path_estimation.hpp"
#include "core/sfm/colmap_runner.hpp"
#include "core/sfm/dense_tracks.hpp"
#include "core/sfm/exif.hpp"
#include "core/sfm/feature_tracks.hpp"
#include "core/sfm/focal_starts.hpp"
#include "core/sfm/geometry.hpp"
#include "core/sfm/import_model.hpp"
#include "core/sfm/incremental.hpp"
#include "core/sfm/view_graph.hpp"

namespace prism3d::sfm {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

class StageTimer {
 public:
  StageTimer(InitStats& stats, bool quiet) : stats_(stats), quiet_(quiet), start_(Clock::now()), last_(start_) {}
  void log(const std::string& line) const {
    if (!quiet_) std::fprintf(stderr, "[init %6.1fs] %s\n", seconds_since(start_), line.c_str());
  }
  void stage(const std::string& name, const std::string& detail) {
    const double s = seconds_since(last_);
    stats_.timings.emplace_back(name, s);
    last_ = Clock::now();
    log(name + ": " + detail + " (" + format(s) + " s)");
  }
  double total() const { return seconds_since(start_); }

 private:
  static double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  }
  static std::string format(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", s);
    return buf;
  }
  InitStats& stats_;
  bool quiet_;
  Clock::time_point start_, last_;
};

struct WorkingImages {
  std::vector<cv::Mat> grey;    // CV_8U
  std::vector<cv::Mat> colour;  // CV_8UC3, RGB
  double sx = 1, sy = 1;        // full = working * s
};

// The grey working images every correspondence search (view graph, flow, SIFT) sees, low-passed
// by a Gaussian of sigma presmooth px after the resize.
WorkingImages to_working(const std::vector<io::Image>& images, int max_side, double presmooth) {
  WorkingImages w;
  const int W = images.front().width, H = images.front().height;
  const double s = std::max(1.0, static_cast<double>(std::max(W, H)) / std::max(16, max_side));
  const cv::Size size(std::max(16, static_cast<int>(std::lround(W / s))), std::max(16, static_cast<int>(std::lround(H / s))));
  w.sx = static_cast<double>(W) / size.width;
  w.sy = static_cast<double>(H) / size.height;
  for (const auto& img : images) {
    if (img.width != W || img.height != H)
      throw Error("builtin SfM: all images must have one size (" + std::to_string(W) + "x" + std::to_string(H) +
                  "), got " + std::to_string(img.width) + "x" + std::to_string(img.height));
    cv::Mat rgb(img.height, img.width, CV_32FC3, const_cast<float*>(img.data.data()));
    cv::Mat small, rgb8, grey;
    if (size.width != W || size.height != H)
      cv::resize(rgb, small, size, 0, 0, cv::INTER_AREA);
    else
      small = rgb;
    small.convertTo(rgb8, CV_8UC3, 255.0);
    cv::cvtColor(rgb8, grey, cv::COLOR_RGB2GRAY);
    if (presmooth > 0) cv::GaussianBlur(grey, grey, cv::Size(0, 0), presmooth);
    w.grey.push_back(grey);
    w.colour.push_back(rgb8);
  }
  return w;
}

std::array<std::uint8_t, 3> track_colour(const SfmTrack& track, const SfmState& state, const WorkingImages& w) {
  double sum[3] = {0, 0, 0};
  int n = 0;
  for (const auto& o : track.obs) {
    if (!o.inlier || !state.poses[o.image].registered) continue;
    const cv::Mat& img = w.colour[o.image];
    const int x = std::clamp(static_cast<int>(o.xy.x()), 0, img.cols - 1);
    const int y = std::clamp(static_cast<int>(o.xy.y()), 0, img.rows - 1);
    const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
    for (int k = 0; k < 3; ++k) sum[k] += c[k];
    ++n;
  }
  std::array<std::uint8_t, 3> rgb{0, 0, 0};
  for (int k = 0; k < 3 && n; ++k) rgb[k] = static_cast<std::uint8_t>(std::lround(sum[k] / n));
  return rgb;
}

io::ColmapModel to_colmap(const SfmState& state, const WorkingImages& w, const std::vector<std::string>& names,
                          int full_w, int full_h, math::CameraModel model) {
  io::ColmapModel out;
  math::CameraIntrinsics cam;
  cam.camera_id = 1;
  cam.width = static_cast<std::uint64_t>(full_w);
  cam.height = static_cast<std::uint64_t>(full_h);
  if (model == math::CameraModel::kSimpleRadial) {
    cam.model = model;
    cam.params = {state.camera.f * 0.5 * (w.sx + w.sy), full_w / 2.0, full_h / 2.0, state.camera.k1};
  } else {
    cam.model = math::CameraModel::kPinhole;
    cam.params = {state.camera.f * w.sx, state.camera.f * w.sy, full_w / 2.0, full_h / 2.0};
  }
  out.cameras[1] = cam;
  for (size_t i = 0; i < state.poses.size(); ++i) {
    if (!state.poses[i].registered) continue;
    io::ColmapImage img;
    img.image_id = static_cast<std::uint32_t>(i + 1);
    img.camera_id = 1;
    img.name = names[i];
    img.qvec = math::rotation_to_quaternion<double>(pose_rotation(state.poses[i]));
    img.tvec = state.poses[i].translation;
    out.images[img.image_id] = std::move(img);
  }
  std::uint64_t next_id = 1;
  for (const auto& track : state.tracks) {
    if (!track.has_point) continue;
    io::ColmapPoint3D p;
    p.point3d_id = next_id++;
    p.xyz = track.xyz;
    p.rgb = track_colour(track, state, w);
    double err = 0;
    for (const auto& o : track.obs) {
      if (!o.inlier || !state.poses[o.image].registered) continue;
      io::ColmapImage& img = out.images.at(static_cast<std::uint32_t>(o.image + 1));
      p.track.push_back({img.image_id, static_cast<std::uint32_t>(img.xys.size())});
      img.xys.emplace_back(o.xy.x() * w.sx, o.xy.y() * w.sy);
      img.point3d_ids.push_back(static_cast<std::int64_t>(p.point3d_id));
      err += reprojection_error(state, track, o) * 0.5 * (w.sx + w.sy);
    }
    p.error = p.track.empty() ? 0 : err / p.track.size();
    out.points[p.point3d_id] = std::move(p);
  }
  return out;
}

void fill_model_stats(InitResult& r) {
  r.stats.registered_images = static_cast<int>(r.model.images.size());
  r.stats.points = r.model.points.size();
  double sum = 0;
  size_t n = 0;
  for (const auto& [id, p] : r.model.points) {
    sum += p.error * p.track.size();
    n += p.track.size();
  }
  r.stats.mean_reprojection_error_px = n ? sum / n : 0;
  if (!r.model.cameras.empty()) r.stats.focal_px = r.model.cameras.begin()->second.params.at(0);
}

}  // namespace

HeavyPass parse_heavy_pass(const std::string& name) {
  if (name == "paths") return HeavyPass::kBlurPaths;
  if (name == "presmooth") return HeavyPass::kPresmooth;
  throw Error("--heavy-pass: expected paths or presmooth, got '" + name + "'");
}

InitMethod parse_init_method(const std::string& name) {
  if (name == "builtin") return InitMethod::kBuiltin;
  if (name == "colmap") return InitMethod::kColmap;
  if (name == "import") return InitMethod::kImport;
  throw Error("--method: expected builtin, colmap or import, got '" + name + "'");
}

std::vector<fs::path> scene_image_paths(const fs::path& scene) {
  auto paths = io::list_images(scene / "images");
  if (paths.empty()) paths = io::list_images(scene);
  if (paths.empty()) throw Error(scene.string() + ": no PNG/JPEG images in images/ or in the folder itself");
  return paths;
}

namespace {

struct ViewGraph {
  std::vector<std::pair<int, int>> edges;
  std::set<std::pair<int, int>> guessed;  // loop closures by similarity (a < b), to be confirmed
};

ViewGraph builtin_view_graph(const std::vector<cv::Mat>& grey, const InitOptions& options) {
  ViewGraph g;
  const int n = static_cast<int>(grey.size());
  const cv::Mat similarity = thumbnail_similarity(grey);
  if (options.view_graph == ViewGraphMode::kSequential) {
    // Name order, plus the most similar views elsewhere in the sequence (loop closures: a path
    // around a scene comes back to where it started).
    g.edges = sequential_pairs(n, options.sequence_offsets, options.sequence_wrap);
    std::set<std::pair<int, int>> in_order;
    for (auto [a, b] : g.edges) in_order.insert({std::min(a, b), std::max(a, b)});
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

// SIFT is matched only on the pairs whose flow was kept (consistent, and a guessed loop closure
// also confirmed by a triangle): fundamental-matrix RANSAC alone passes matches between
// look-alike views and repeated texture (an orbit on a checker floor before a brick wall), which
// the flow's triangle checks catch.
std::vector<std::pair<int, int>> feature_pairs(const TrackingResult& tracking) {
  std::set<std::pair<int, int>> pairs;
  for (const auto& p : tracking.pairs)
    if (p.kept) pairs.insert({std::min(p.a, p.b), std::max(p.a, p.b)});
  return {pairs.begin(), pairs.end()};
}

// A refit refines a model; one whose focal length moved by more than this factor ran into the
// degenerate far-away solution (forward level 11: all tracks triangulated afresh with the features
// took the focal from 220 to 31000 px, the rotations 175 degrees off) and is not kept.
constexpr double kMaxRefitFocalChange = 1.5;
bool focal_kept(const SfmState& model, const SfmState& refit) {
  return focal_within(model.camera.f, refit.camera.f, kMaxRefitFocalChange);
}

// Views the fine refit still cannot register under the majority rule get a PnP that agrees with
// 40 % of their matches: object level 1 left views 8 and 9 out at 45 % (99 of 214), and at 40 %
// they join with the right poses (20/20 views, 0.57 %). Taken in every stage the lower ratio let
// wrong poses into models that registered every view (object level 3 0.24 -> 3.2 %, level 7
// 2.0 -> 11 %); in the last refit the other views are already placed by a finished model.
constexpr double kLastRefitPnpInlierRatio = 0.4;

// Fine-scale feature observations get more weight than flow observations: at the GT poses of
// the sharp synth scenes their residuals are 2x smaller (variance 4x), and flow errors are pulled
// one way per image by the blur (docs/results.md, issue 6, session 8). Coarse keypoints, all
// that heavy blur leaves, already weigh less (FeatureOptions::full_weight_size).
std::vector<SfmTrack> weighted_feature_tracks(const std::vector<cv::Mat>& grey,
                                              const std::vector<std::pair<int, int>>& pairs, double weight) {
  std::vector<SfmTrack> tracks = feature_tracks(grey, pairs).tracks;
  for (auto& t : tracks)
    for (auto& o : t.obs) o.weight *= static_cast<float>(weight);
  return tracks;
}

TrackingOptions builtin_tracking_options(const InitOptions& options, const WorkingImages& work) {
  TrackingOptions t;
  if (!options.blur_paths.empty()) {
    if (options.blur_paths.size() != work.grey.size())
      throw Error("builtin SfM: " + std::to_string(options.blur_paths.size()) + " blur paths for " +
                  std::to_string(work.grey.size()) + " images");
    const float s = static_cast<float>(2.0 / (work.sx + work.sy));
    for (BlurPath p : options.blur_paths) {
      for (auto& d : p) d *= s;
      t.blur_paths.push_back(centred(std::move(p)));
    }
  }
  t.query_frames = options.query_frames;
  t.grid_spacing = options.grid_spacing;
  t.fb_threshold = options.fb_threshold_px;
  t.dis_preset = options.dis_preset;
  return t;
}

// One complete builtin reconstruction (tracking, focal starts, bundle adjustment) at the working
// resolution whose longest side is max_side.
InitResult reconstruct_builtin(const std::vector<io::Image>& images, const std::vector<std::string>& names,
                               const InitOptions& options, int max_side, double presmooth) {
  InitResult result;
  result.stats.method = "builtin";
  result.stats.total_images = static_cast<int>(images.size());
  StageTimer timer(result.stats, options.quiet);
  const int W = images.front().width, H = images.front().height;
  const WorkingImages work = to_working(images, max_side, presmooth);
  timer.stage("prepare", std::to_string(images.size()) + " images at " + std::to_string(work.grey[0].cols) + "x" +
                             std::to_string(work.grey[0].rows) + ", low-passed by sigma " + std::to_string(presmooth) +
                             " px");

  const int n = static_cast<int>(images.size());
  const ViewGraph graph = builtin_view_graph(work.grey, options);
  const auto& edges = graph.edges;
  timer.stage("view graph", std::to_string(edges.size()) + " pairs");
  TrackingOptions topt = builtin_tracking_options(options, work);
  if (options.estimate_blur_paths && topt.blur_paths.empty()) {
    const BlurPathEstimate e = estimate_blur_paths(work.grey, edges);
    topt.blur_paths = e.paths;
    timer.stage("blur paths", "estimated for " + std::to_string(n) + " views, cost " + std::to_string(e.cost_start) +
                                  " -> " + std::to_string(e.cost_end));
  }
  result.stats.blur_paths = !topt.blur_paths.empty();
  TrackingResult tracking = track_dense(work.grey, edges, topt, graph.guessed);
  result.stats.tracks = static_cast<int>(tracking.tracks.size());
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
    for (int v : tracking.unrelated_views)
      timer.log("view " + names[v] + " left out: its best pair is under " +
                std::to_string(topt.min_view_consistency_ratio) + " x the consistency of the median view's");
  }
  timer.stage("tracking", std::to_string(edges.size()) + " pairs, " + std::to_string(tracking.flows) + " flows, " +
                              std::to_string(tracking.tracks.size()) + " tracks, mean FB error " +
                              std::to_string(tracking.mean_fb_error) + " px");

  std::vector<SfmTrack> features;
  if (options.feature_tracks) {
    const auto pairs = feature_pairs(tracking);
    features = weighted_feature_tracks(work.grey, pairs, options.feature_weight);
    result.stats.feature_tracks = static_cast<int>(features.size());
    timer.stage("features", std::to_string(features.size()) + " SIFT tracks from " + std::to_string(pairs.size()) +
                                " pairs");
  }

  SfmState state;
  state.camera.width = work.grey[0].cols;
  state.camera.height = work.grey[0].rows;
  state.camera.cx = state.camera.width / 2.0;
  state.camera.cy = state.camera.height / 2.0;
  const double focal_full = options.focal_px > 0 ? options.focal_px : 1.2 * std::max(W, H);
  state.camera.f = focal_full / (0.5 * (work.sx + work.sy));
  state.poses.resize(n);
  const std::vector<SfmTrack> flow_tracks = features.empty() ? std::vector<SfmTrack>{} : tracking.tracks;
  state.tracks = std::move(tracking.tracks);

  if (options.focal_px <= 0) {
    state.camera.f = estimate_focal(state);
    timer.stage("focal", "estimated " + std::to_string(state.camera.f * 0.5 * (work.sx + work.sy)) +
                             " px (full resolution) from the essential matrices of the best pairs");
  }
  IncrementalOptions iopt;
  iopt.min_tri_angle_deg = options.min_tri_angle_deg;
  iopt.bundle.refine_focal = options.refine_focal;
  iopt.bundle.refine_distortion = options.camera_model == math::CameraModel::kSimpleRadial;
  iopt.log = [&](const std::string& line) { timer.log(line); };
  // A given focal length is trusted as it is; an estimated one is only a starting point.
  FocalStartOptions starts;
  if (options.focal_px > 0 || !options.refine_focal) {
    starts.factors = {1.0};
    starts.retry_refined = false;
  }
  FocalStartReport passes;
  state = reconstruct_from_focal_starts(state, iopt, starts, &passes);
  IncrementalReport rep = passes.best;
  if (passes.passes > 1)
    timer.log("kept the model started from focal " + std::to_string(passes.start_focal * 0.5 * (work.sx + work.sy)) +
              " px (full resolution) of " + std::to_string(passes.passes) + " starts");
  timer.stage("reconstruction", std::to_string(rep.registered) + "/" + std::to_string(n) + " images, " +
                                    std::to_string(rep.points) + " points, mean error " +
                                    std::to_string(rep.mean_error_px) + " px (working resolution)");
  if (!features.empty()) {
    // The features only refine the model the flow tracks made: in the incremental stage they
    // changed which pair starts it and which views PnP takes on the object orbit (level 3: 20/20
    // views at 1.3 % -> 18/20 at 63 %), while from the finished poses the reprojection filter
    // sheds their few wrong matches. They are added to the model's points; where views are still
    // unregistered, all flow tracks are also triangulated afresh with them, which can register
    // those views (object level 7: 17/20 views kept, 20/20 afresh), and the model with more
    // views is kept.
    SfmState refit = state;
    IncrementalReport r = extend_with_tracks(refit, features, iopt);
    if (!focal_kept(state, refit)) r.registered = -1;
    if (r.registered < n) {
      SfmState afresh = state;
      std::vector<SfmTrack> tracks = flow_tracks;
      tracks.insert(tracks.end(), features.begin(), features.end());
      const IncrementalReport ra = refit_with_tracks(afresh, std::move(tracks), iopt);
      const bool sane = focal_kept(state, afresh);
      timer.log("feature refit: " + std::to_string(r.registered) + " views with the model's points, " +
                std::to_string(ra.registered) + " with all tracks triangulated afresh" +
                (sane ? "" : " (focal ran away: not kept)"));
      if (sane && ra.registered > r.registered) refit = std::move(afresh), r = ra;
    }
    const bool kept = r.registered >= rep.registered;  // it never gives up a registered view
    timer.stage("feature refit", std::string(kept ? "" : "not kept: ") + std::to_string(r.registered) + " images, " +
                                     std::to_string(r.points) + " points, mean error " +
                                     std::to_string(r.mean_error_px) + " px");
    if (kept) state = std::move(refit), rep = r;
  }
  if (options.fine_flow_refit) {
    // DIS stops at half resolution by default: robust under heavy blur, but at light blur tracks
    // from full-resolution flow are twice as precise (forward level 1: median error at the GT
    // poses 0.31 -> 0.18 px), while under heavy blur they are noisier and start the incremental
    // stage in wrong minima. So they only refit the finished model, and the refit is kept when it
    // explains its tracks clearly better, which is how the two track sets' noise shows without GT
    // (levels 1: 0.67-0.69 x the mean error; level 7: 0.997 x, and there the refit was worse).
    // A refit that registers more views is kept as in the other stages: its error counts views
    // the model lacks (object level 9: 18 views at 0.53 px were refused for 5 at 0.41 px).
    TrackingOptions fine = topt;
    fine.dis_finest_scale = 0;
    TrackingResult fine_tracks = track_dense(work.grey, edges, fine, graph.guessed);
    fine_tracks.tracks.insert(fine_tracks.tracks.end(), features.begin(), features.end());
    SfmState refit = state;
    IncrementalOptions last = iopt;
    last.last_resort_pnp_inlier_ratio = kLastRefitPnpInlierRatio;
    const IncrementalReport r = refit_with_tracks(refit, std::move(fine_tracks.tracks), last);
    const bool sane = r.observations > 0 && focal_kept(state, refit);
    const bool better = sane && (r.registered > rep.registered ||
                                 (r.registered == rep.registered &&
                                  r.mean_error_px < options.fine_refit_max_error_ratio * rep.mean_error_px));
    timer.stage("fine refit", std::string(better ? "kept" : "not kept") + ": " + std::to_string(r.registered) +
                                  " images, mean error " + std::to_string(r.mean_error_px) + " px vs " +
                                  std::to_string(rep.mean_error_px) + " px");
    if (better) {
      state = std::move(refit);
      result.stats.fine_refit = true;
    }
  }

  result.model = to_colmap(state, work, names, W, H, options.camera_model);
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
  if (images.size() < 2) throw Error("builtin SfM: needs at least 2 images, got " + std::to_string(images.size()));
  cv::setNumThreads(std::max(1, options.threads));
  TrackingInputs in;
  in.work = to_working(images, std::min(options.max_side, std::max(images[0].width, images[0].height)),
                       options.presmooth_px);
  in.graph = builtin_view_graph(in.work.grey, options);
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
  return at_working_resolution(track_dense(in.work.grey, in.graph.edges, t, in.graph.guessed).tracks, in.work);
}

BuiltinTracks builtin_feature_tracks(const std::vector<io::Image>& images, const InitOptions& options) {
  const TrackingInputs in = tracking_inputs(images, options);
  const TrackingResult flow =
      track_dense(in.work.grey, in.graph.edges, builtin_tracking_options(options, in.work), in.graph.guessed);
  return at_working_resolution(weighted_feature_tracks(in.work.grey, feature_pairs(flow), options.feature_weight),
                               in.work);
}

InitResult initialize_builtin(const std::vector<io::Image>& images, const std::vector<std::string>& names,
                              const InitOptions& options) {
  if (images.size() < 2) throw Error("builtin SfM: needs at least 2 images, got " + std::to_string(images.size()));
  if (names.size() != images.size()) throw Error("builtin SfM: one name per image expected");
  cv::setNumThreads(std::max(1, options.threads));
  const int n = static_cast<int>(images.size());
  const int full_side = std::min(options.max_side, std::max(images.front().width, images.front().height));
  InitResult best;
  bool have = false;
  std::exception_ptr first_error;
  double seconds = 0;
  double presmooth = options.presmooth_px;
  // A later attempt replaces the best so far when it registers more views, or as many when
  // `on_tie` (the heavy-blur pass below, which is the more accurate there).
  auto attempt = [&](int side, double sigma, bool on_tie, const InitOptions& o) {
    try {
      InitResult r = reconstruct_builtin(images, names, o, side, sigma);
      seconds += r.stats.seconds;
      const int reg = r.stats.registered_images, best_reg = have ? best.stats.registered_images : -1;
      if (reg > best_reg || (on_tie && reg == best_reg)) best = std::move(r), have = true, presmooth = sigma;
    } catch (const Error& e) {
      if (!first_error) first_error = std::current_exception();
      if (!options.quiet) std::fprintf(stderr, "[init] working side %d px: %s\n", side, e.what());
    }
  };
  // Under the heaviest blur a view can stay unregistered at full resolution while a smaller
  // working resolution (the blur shrinks with it) registers it; at light blur the full
  // resolution is the more accurate (docs/results.md, issue 6), so it is kept whenever it
  // registers everything, and a smaller one only replaces it by registering more views.
  auto with_retries = [&](double sigma) {
    int side = full_side;
    attempt(side, sigma, false, options);
    for (int k = 0; k < options.fallback_resolutions && (!have || best.stats.registered_images < n); ++k) {
      side = static_cast<int>(std::lround(side * 0.75));
      if (side < 64) break;
      if (!options.quiet)
        std::fprintf(stderr, "[init] %d/%d views registered: again at working side %d px\n",
                     have ? best.stats.registered_images : 0, n, side);
      attempt(side, sigma, false, options);
    }
  };
  with_retries(presmooth);
  // Under heavy blur the flow between two differently blurred images locks onto details of each
  // blur kernel, and a stronger low-pass leaves mostly each kernel's centroid, i.e. the
  // exposure's mean pose: at levels 7-11 it cuts the forward scenes' error by a third, while at light
  // blur it only throws detail away (docs/results.md, issue 6, session 10). The mean
  // reprojection error of the model found so far tells the two apart without GT; the pass runs at
  // that model's working resolution.
  // Where no model registered every view, the pass also runs, but there it must register more
  // views to be kept; where none registered at all it goes through the resolution retries too (a
  // forward scene at level 11, 400 px: no pair at sigma 1 on any side, 19/20 views at sigma 3, 225 px).
  if (options.heavy_presmooth_px > presmooth) {
    const double working_error = have ? best.stats.mean_reprojection_error_px * best.stats.working_side_px /
                                            std::max(images.front().width, images.front().height)
                                      : 0.0;
    const bool heavy = have && working_error > options.heavy_blur_error_px;
    const bool missing = !have || best.stats.registered_images < n;
    // A first pass already on estimated paths (--estimate-blur-paths) is what the path pass would redo.
    const bool repeat = heavy && !missing && options.heavy_pass == HeavyPass::kBlurPaths && options.estimate_blur_paths;
    if ((heavy || missing) && !repeat) {
      // Blur paths, where they apply, do the heavy sigma's job better: on the forward benchmark
      // from level 5 and on 9 of the 11 heavy scenes of two seeds (docs/results.md, issue 6,
      // session 12). They need a model of every view to be worth it, like the sigma's on_tie.
      const bool paths = heavy && !missing && options.heavy_pass == HeavyPass::kBlurPaths;
      if (!options.quiet) {
        if (heavy)
          std::fprintf(stderr, "[init] mean reprojection error %.3f px (working resolution) > %.3f: heavy blur, ",
                       working_error, options.heavy_blur_error_px);
        else
          std::fprintf(stderr, "[init] %d/%d views registered: ", have ? best.stats.registered_images : 0, n);
        if (paths)
          std::fprintf(stderr, "again with estimated blur paths and blur-equalised flow\n");
        else
          std::fprintf(stderr, "again with the images low-passed by sigma %.2f px\n", options.heavy_presmooth_px);
      }
      if (paths) {
        InitOptions po = options;
        po.estimate_blur_paths = true;
        attempt(best.stats.working_side_px, presmooth, true, po);
      } else if (have) {
        attempt(best.stats.working_side_px, options.heavy_presmooth_px, heavy, options);
      } else {  // nothing to lose: the resolution retries again, at the heavy sigma
        with_retries(options.heavy_presmooth_px);
      }
    }
  }
  if (!have) std::rethrow_exception(first_error);
  best.stats.seconds = seconds;
  best.stats.presmooth_px = presmooth;
  return best;
}

InitResult initialize(const fs::path& scene, const InitOptions& options) {
  const auto start = Clock::now();
  InitResult result;
  switch (options.method) {
    case InitMethod::kBuiltin: {
      const auto paths = scene_image_paths(scene);
      std::vector<io::Image> images;
      std::vector<std::string> names;
      for (const auto& p : paths) {
        images.push_back(io::read_image(p));
        names.push_back(p.filename().string());
      }
      InitOptions o = options;
      if (o.focal_px <= 0) {
        const auto f = focal_from_exif(paths.front(), images.front().width, images.front().height);
        if (f) {
          o.focal_px = *f;
          if (!options.quiet) std::fprintf(stderr, "[init] focal %.1f px from EXIF\n", *f);
        }
      }
      result = initialize_builtin(images, names, o);
      break;
    }
    case InitMethod::kColmap: {
      const auto paths = scene_image_paths(scene);
      ColmapRunOptions c;
      c.binary = options.colmap_binary;
      c.sequential = options.colmap_sequential;
      c.keep_workspace = options.keep_workspace;
      c.threads = options.threads;
      StageTimer timer(result.stats, options.quiet);
      c.log = [&](const std::string& line) { timer.log(line); };
      result.model = run_colmap(paths.front().parent_path(), c);
      result.stats.method = "colmap";
      result.stats.total_images = static_cast<int>(paths.size());
      fill_model_stats(result);
      timer.stage("colmap", std::to_string(result.stats.registered_images) + "/" +
                                std::to_string(result.stats.total_images) + " images registered");
      break;
    }
    case InitMethod::kImport: {
      const auto paths = scene_image_paths(scene);
      const fs::path dir = options.import_model.empty() ? io::find_colmap_model_dir(scene) : options.import_model;
      if (dir.empty() || !io::is_colmap_model_dir(dir))
        throw Error("import: no COLMAP model in " + (dir.empty() ? (scene / "sparse").string() : dir.string()) +
                    " (give one with --model DIR)");
      result.model = io::read_colmap_model(dir);
      const ImportReport rep = fit_model_to_images(result.model, paths.front().parent_path());
      result.stats.method = "import";
      result.stats.total_images = static_cast<int>(paths.size());
      fill_model_stats(result);
      result.stats.registered_images = rep.images_matched;
      if (!options.quiet)
        std::fprintf(stderr, "[init] imported %s: %d images matched, %d camera(s) rescaled\n", dir.c_str(),
                     rep.images_matched, rep.cameras_rescaled);
      break;
    }
  }
  result.stats.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace prism3d::sfm
