// Incremental SfM over dense tracks.
#include "core/sfm/incremental.hpp"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <limits>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <sstream>

#include "core/common/error.hpp"
#include "core/math/so3.hpp"
#include "core/sfm/geometry.hpp"

namespace prism3d::sfm {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct InitialPair {
  int a = -1, b = -1;
  int inliers = 0;
  double median_angle_deg = 0;
  double score = -1;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

void say(const IncrementalOptions& o, const std::string& line) {
  if (o.log) o.log(line);
}

// Pixel positions (in a, in b) of every track seen by both images.
std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> shared_observations(const SfmState& state, int a, int b) {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> out;
  for (const auto& track : state.tracks) {
    const SfmObservation *oa = nullptr, *ob = nullptr;
    for (const auto& o : track.obs) {
      if (o.image == a) oa = &o;
      if (o.image == b) ob = &o;
    }
    if (oa && ob) out.emplace_back(oa->xy, ob->xy);
  }
  return out;
}

InitialPair evaluate_pair(const SfmState& state, int a, int b, const IncrementalOptions& options) {
  InitialPair pair;
  pair.a = a;
  pair.b = b;
  std::vector<cv::Point2d> pa, pb;
  for (const auto& [xa, xb] : shared_observations(state, a, b)) {
    const Eigen::Vector2d na = pixel_to_normalized(state.camera, xa);
    const Eigen::Vector2d nb = pixel_to_normalized(state.camera, xb);
    pa.emplace_back(na.x(), na.y());
    pb.emplace_back(nb.x(), nb.y());
  }
  if (static_cast<int>(pa.size()) < options.min_init_inliers) return pair;
  cv::Mat mask;
  cv::Mat E = cv::findEssentialMat(pa, pb, 1.0, cv::Point2d(0, 0), cv::RANSAC, 0.999,
                                   options.essential_px / state.camera.f, mask);
  if (E.rows < 3 || E.cols != 3) return pair;
  E = E.rowRange(0, 3).clone();
  cv::Mat R, t;
  const int good = cv::recoverPose(E, pa, pb, R, t, 1.0, cv::Point2d(0, 0), mask);
  if (good < options.min_init_inliers) return pair;
  Eigen::Matrix3d Re;
  Eigen::Vector3d te;
  for (int r = 0; r < 3; ++r) {
    te(r) = t.at<double>(r);
    for (int c = 0; c < 3; ++c) Re(r, c) = R.at<double>(r, c);
  }
  Eigen::Matrix<double, 3, 4> P1 = Eigen::Matrix<double, 3, 4>::Zero(), P2;
  P1.leftCols<3>().setIdentity();
  P2.leftCols<3>() = Re;
  P2.col(3) = te;
  const Eigen::Vector3d c1 = Eigen::Vector3d::Zero(), c2 = -Re.transpose() * te;
  std::vector<double> angles;
  for (size_t i = 0; i < pa.size(); ++i) {
    if (!mask.at<unsigned char>(static_cast<int>(i))) continue;
    const auto X = triangulate_dlt({P1, P2}, {Eigen::Vector2d(pa[i].x, pa[i].y), Eigen::Vector2d(pb[i].x, pb[i].y)});
    if (X) angles.push_back(triangulation_angle(c1, c2, *X));
  }
  if (angles.empty()) return pair;
  std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
  pair.inliers = good;
  pair.median_angle_deg = angles[angles.size() / 2] / kDeg;
  // A wrong pair (flow locked onto periodic texture, chained tracks that drifted) fits an
  // essential matrix with few inliers and absurd, large angles: the angle only counts up to
  // max_init_angle_deg, and most correspondences must be inliers.
  if (good < options.min_init_inlier_ratio * static_cast<double>(pa.size())) return pair;
  pair.score = good * std::min(pair.median_angle_deg, options.max_init_angle_deg);
  pair.R = Re;
  pair.t = te;
  return pair;
}

InitialPair choose_initial_pair(const SfmState& state, const IncrementalOptions& options) {
  const int n = static_cast<int>(state.poses.size());
  std::vector<int> common(n * n, 0);
  for (const auto& track : state.tracks)
    for (size_t i = 0; i < track.obs.size(); ++i)
      for (size_t j = i + 1; j < track.obs.size(); ++j) ++common[track.obs[i].image * n + track.obs[j].image];
  std::vector<std::pair<int, int>> candidates;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (common[a * n + b] >= options.min_init_inliers) candidates.push_back({a, b});
  std::sort(candidates.begin(), candidates.end(),
            [&](auto x, auto y) { return common[x.first * n + x.second] > common[y.first * n + y.second]; });
  if (candidates.size() > 60) candidates.resize(60);
  InitialPair best, best_any;
  for (auto [a, b] : candidates) {
    const InitialPair p = evaluate_pair(state, a, b, options);
    if (p.score < 0) continue;
    if (p.score > best_any.score) best_any = p;
    if (p.median_angle_deg >= options.min_init_angle_deg && p.score > best.score) best = p;
  }
  return best.score >= 0 ? best : best_any;
}

TriangulationCheck check_with(const IncrementalOptions& o, double px) {
  return TriangulationCheck{o.min_tri_angle_deg * kDeg, px};
}

int triangulate_missing(SfmState& state, const TriangulationCheck& check) {
  int added = 0;
  for (auto& track : state.tracks) {
    if (track.has_point) continue;
    int views = 0;
    for (const auto& o : track.obs) views += o.inlier && state.poses[o.image].registered;
    if (views >= 2 && triangulate_track(state, track, check)) ++added;
  }
  return added;
}

// Checks the observations of newly registered image `image` on existing points.
void check_new_observations(SfmState& state, int image, double max_px) {
  for (auto& track : state.tracks) {
    if (!track.has_point) continue;
    for (auto& o : track.obs)
      if (o.image == image && o.inlier && !(reprojection_error(state, track, o) <= max_px)) o.inlier = false;
  }
}

// Nearest-neighbour distance of every registered camera centre (NaN where unregistered).
std::vector<double> nn_distances(const SfmState& state) {
  const int n = static_cast<int>(state.poses.size());
  std::vector<Eigen::Vector3d> c(n);
  for (int i = 0; i < n; ++i)
    if (state.poses[i].registered) c[i] = camera_centre(state.poses[i]);
  std::vector<double> nn(n, std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < n; ++i) {
    if (!state.poses[i].registered) continue;
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j)
      if (j != i && state.poses[j].registered) best = std::min(best, (c[i] - c[j]).norm());
    nn[i] = best;
  }
  return nn;
}

double median_of(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

bool register_image(SfmState& state, int image, const IncrementalOptions& options, int* inlier_count) {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> pixels;
  for (const auto& track : state.tracks) {
    if (!track.has_point) continue;
    for (const auto& o : track.obs)
      if (o.image == image && o.inlier) {
        const Eigen::Vector2d u = undistort_pixel(state.camera, o.xy);
        object.emplace_back(track.xyz.x(), track.xyz.y(), track.xyz.z());
        pixels.emplace_back(u.x(), u.y());
      }
  }
  *inlier_count = 0;
  if (static_cast<int>(object.size()) < options.min_pnp_inliers) return false;
  const cv::Matx33d K(state.camera.f, 0, state.camera.cx, 0, state.camera.f, state.camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  if (!cv::solvePnPRansac(object, pixels, K, cv::noArray(), rvec, tvec, false, 200, options.pnp_px, 0.999, inliers,
                          cv::SOLVEPNP_EPNP))
    return false;
  if (static_cast<int>(inliers.size()) < options.min_pnp_inliers ||
      inliers.size() < options.min_pnp_inlier_ratio * object.size())
    return false;
  std::vector<cv::Point3d> in_obj;
  std::vector<cv::Point2d> in_pix;
  for (int i : inliers) {
    in_obj.push_back(object[i]);
    in_pix.push_back(pixels[i]);
  }
  cv::solvePnPRefineLM(in_obj, in_pix, K, cv::noArray(), rvec, tvec);
  SfmPose& pose = state.poses[image];
  for (int r = 0; r < 3; ++r) {
    pose.rotation(r) = rvec.at<double>(r);
    pose.translation(r) = tvec.at<double>(r);
  }
  if (!pose.rotation.allFinite() || !pose.translation.allFinite()) return false;
  pose.registered = true;
  const std::vector<int> far = far_cameras(state, options.max_centre_jump);
  if (std::find(far.begin(), far.end(), image) != far.end()) {
    pose.registered = false;
    say(options, "refused image " + std::to_string(image) + ": PnP put it far from every other camera");
    return false;
  }
  *inlier_count = static_cast<int>(inliers.size());
  return true;
}

// Registers every image it can, most 2D-3D correspondences first. Returns how many it added.
int register_remaining(SfmState& state, const IncrementalOptions& options, int* ba_mark) {
  const int n = static_cast<int>(state.poses.size());
  int added = 0;
  std::vector<bool> failed(n, false);
  while (true) {
    std::vector<int> count(n, 0);
    for (const auto& track : state.tracks)
      if (track.has_point)
        for (const auto& o : track.obs)
          if (o.inlier) ++count[o.image];
    int best = -1;
    for (int i = 0; i < n; ++i)
      if (!state.poses[i].registered && !failed[i] && (best < 0 || count[i] > count[best])) best = i;
    if (best < 0 || count[best] < options.min_pnp_inliers) break;
    int inliers = 0;
    if (!register_image(state, best, options, &inliers)) {
      failed[best] = true;
      continue;
    }
    ++added;
    std::fill(failed.begin(), failed.end(), false);
    check_new_observations(state, best, options.pnp_px);
    const int tri = triangulate_missing(state, check_with(options, options.filter_px.front()));
    int registered = 0;
    for (const auto& p : state.poses) registered += p.registered;
    std::ostringstream line;
    line << "registered image " << best << " (" << inliers << " PnP inliers, " << tri << " new points), " << registered
         << "/" << n;
    say(options, line.str());
    if (registered >= *ba_mark * 5 / 4 || registered < 8) {
      BundleOptions ba = options.bundle;
      ba.max_iterations = std::min(ba.max_iterations, 20);
      ba.refine_focal = ba.refine_focal && registered >= 3;
      ba.refine_distortion = ba.refine_distortion && registered >= 3;
      bundle_adjust(state, ba);
      filter_reprojection(state, options.filter_px.front(), 0.0);
      *ba_mark = registered;
    }
  }
  return added;
}

// Essential-matrix inliers (tight threshold) of pair (a, b) when the focal length is f.
int essential_inliers(const SfmState& state, int a, int b, double f, double px) {
  std::vector<cv::Point2d> pa, pb;
  for (const auto& [xa, xb] : shared_observations(state, a, b)) {
    pa.emplace_back((xa.x() - state.camera.cx) / f, (xa.y() - state.camera.cy) / f);
    pb.emplace_back((xb.x() - state.camera.cx) / f, (xb.y() - state.camera.cy) / f);
  }
  if (pa.size() < 30) return 0;
  cv::Mat mask;
  cv::setRNGSeed(1);
  cv::Mat E = cv::findEssentialMat(pa, pb, 1.0, cv::Point2d(0, 0), cv::RANSAC, 0.999, px / f, mask);
  if (E.empty()) return 0;
  return cv::countNonZero(mask);
}

}  // namespace

std::vector<int> far_cameras(const SfmState& state, double factor) {
  std::vector<int> out;
  if (!(factor > 0)) return out;
  const std::vector<double> nn = nn_distances(state);
  int registered = 0;
  for (const auto& p : state.poses) registered += p.registered;
  if (registered < 4) return out;
  const double med = median_of(nn);
  if (!(med > 0)) return out;
  for (int i = 0; i < static_cast<int>(nn.size()); ++i)
    if (state.poses[i].registered && i != state.gauge_image && i != state.scale_image && !(nn[i] <= factor * med))
      out.push_back(i);
  return out;
}

double estimate_focal(const SfmState& state, int pairs, double px, int threads) {
  const int n = static_cast<int>(state.poses.size());
  std::vector<int> common(n * n, 0);
  for (const auto& track : state.tracks)
    for (size_t i = 0; i < track.obs.size(); ++i)
      for (size_t j = i + 1; j < track.obs.size(); ++j) ++common[track.obs[i].image * n + track.obs[j].image];
  std::vector<std::pair<int, int>> best;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      if (common[a * n + b] >= 50) best.push_back({a, b});
  std::sort(best.begin(), best.end(),
            [&](auto x, auto y) { return common[x.first * n + x.second] > common[y.first * n + y.second]; });
  if (best.size() > static_cast<size_t>(pairs)) best.resize(pairs);
  if (best.empty()) return state.camera.f;
  const double side = std::max(state.camera.width, state.camera.height);
  // Each candidate's score is independent of the others (RANSAC seeds its thread's RNG): they
  // are computed `threads` at a time and compared in order, the same for any thread count.
  auto best_of = [&](const std::vector<double>& candidates, double* f_best, long* s_best) {
    const int count = static_cast<int>(candidates.size());
    std::vector<long> scores(count, 0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, threads))
    for (int i = 0; i < count; ++i)
      for (auto [a, b] : best) scores[i] += essential_inliers(state, a, b, candidates[i], px);
    for (int i = 0; i < count; ++i)
      if (scores[i] > *s_best) *s_best = scores[i], *f_best = candidates[i];
  };
  // Coarse geometric sweep (hfov ~ 110 .. 20 deg), then a finer one around the best value.
  double f_best = state.camera.f;
  long s_best = -1;
  std::vector<double> coarse;
  for (double m = 0.35; m <= 2.85; m *= 1.1) coarse.push_back(m * side);
  best_of(coarse, &f_best, &s_best);
  const double centre = f_best;
  std::vector<double> fine;
  for (double m = 0.95; m <= 1.051; m += 0.01) fine.push_back(m * centre);
  best_of(fine, &f_best, &s_best);
  return f_best;
}

int filter_reprojection(SfmState& state, double max_px, double min_angle_deg) {
  int dropped = 0;
  for (auto& track : state.tracks) {
    if (!track.has_point) continue;
    std::vector<Eigen::Vector3d> centres;
    for (auto& o : track.obs) {
      if (!o.inlier || !state.poses[o.image].registered) continue;
      if (!(reprojection_error(state, track, o) <= max_px)) {
        o.inlier = false;
        ++dropped;
      } else {
        centres.push_back(camera_centre(state.poses[o.image]));
      }
    }
    double max_angle = 0;
    for (size_t i = 0; i < centres.size() && min_angle_deg > 0; ++i)
      for (size_t j = i + 1; j < centres.size(); ++j)
        max_angle = std::max(max_angle, triangulation_angle(centres[i], centres[j], track.xyz));
    if (centres.size() < 2 || (min_angle_deg > 0 && max_angle < min_angle_deg * kDeg)) track.has_point = false;
  }
  return dropped;
}

namespace {

// Rounds of bundle adjustment and reprojection filtering at each threshold of filter_px until
// stable, registering views that become registrable.
void refine_rounds(SfmState& state, const IncrementalOptions& options, int* ba_mark) {
  for (double px : options.filter_px) {
    for (int round = 0; round < options.max_refine_rounds; ++round) {
      const BundleReport r = bundle_adjust(state, options.bundle);
      int dropped = filter_reprojection(state, px, options.min_tri_angle_deg);
      // Bundle adjustment can also carry a weakly held camera away: deregister, register again.
      for (int image : far_cameras(state, options.max_centre_jump)) {
        state.poses[image].registered = false;  // its observations stay, for the new PnP
        ++dropped;
        say(options, "deregistered image " + std::to_string(image) + ": far from every other camera after adjustment");
      }
      const int added_points = triangulate_missing(state, check_with(options, px));
      const int added_images = register_remaining(state, options, ba_mark);
      std::ostringstream line;
      line << "refine " << px << " px round " << round + 1 << ": rms " << r.initial_rms_px << " -> " << r.final_rms_px
           << " px, f " << state.camera.f << ", dropped " << dropped << " obs, +" << added_points << " points, +"
           << added_images << " images";
      say(options, line.str());
      if (added_images == 0 && dropped + added_points <= 0.005 * r.residuals) break;
    }
  }
}

// refine_rounds, then views still out get the last-resort ratio, then the report of the final model.
IncrementalReport refine_until_stable(SfmState& state, const IncrementalOptions& options, int* ba_mark) {
  refine_rounds(state, options, ba_mark);
  const bool views_out =
      std::any_of(state.poses.begin(), state.poses.end(), [](const SfmPose& p) { return !p.registered; });
  if (views_out && options.last_resort_pnp_inlier_ratio > 0 &&
      options.last_resort_pnp_inlier_ratio < options.min_pnp_inlier_ratio) {
    IncrementalOptions relaxed = options;
    relaxed.min_pnp_inlier_ratio = options.last_resort_pnp_inlier_ratio;
    const int added = register_remaining(state, relaxed, ba_mark);
    if (added > 0) {
      say(options, "last resort: +" + std::to_string(added) + " images with PnP inliers under half their matches");
      refine_rounds(state, relaxed, ba_mark);
    }
  }
  IncrementalReport report;
  bundle_adjust(state, options.bundle);
  filter_reprojection(state, options.filter_px.back(), options.min_tri_angle_deg);

  double sum = 0, sq = 0;
  for (const auto& p : state.poses) report.registered += p.registered;
  for (const auto& track : state.tracks) {
    if (!track.has_point) continue;
    ++report.points;
    for (const auto& o : track.obs) {
      if (!o.inlier || !state.poses[o.image].registered) continue;
      const double e = reprojection_error(state, track, o);
      sum += e;
      sq += e * e;
      ++report.observations;
    }
  }
  if (report.observations) {
    report.mean_error_px = sum / report.observations;
    report.rms_error_px = std::sqrt(sq / report.observations);
  }
  return report;
}

}  // namespace

IncrementalReport reconstruct_incremental(SfmState& state, const IncrementalOptions& options) {
  IncrementalReport report;
  // RANSAC draws from OpenCV's thread-local RNG: seeding it makes a pass depend on its inputs
  // only, not on what ran before it (focal starts are compared with each other).
  cv::setRNGSeed(0x5f3d);
  const InitialPair init = choose_initial_pair(state, options);
  if (init.score < 0)
    throw Error("builtin SfM: no image pair with at least " + std::to_string(options.min_init_inliers) +
                " consistent flow tracks and a valid essential matrix (images too blurry, textureless or unrelated?)");
  report.init_a = init.a;
  report.init_b = init.b;
  report.init_inliers = init.inliers;
  report.init_median_angle_deg = init.median_angle_deg;
  {
    std::ostringstream line;
    line << "initial pair " << init.a << "-" << init.b << ": " << init.inliers << " inliers, median angle "
         << init.median_angle_deg << " deg";
    say(options, line.str());
  }
  for (auto& p : state.poses) p = SfmPose{};
  state.poses[init.a].registered = true;
  state.poses[init.b].registered = true;
  state.poses[init.b].rotation = math::so3_log<double>(init.R);
  state.poses[init.b].translation = init.t;
  state.gauge_image = init.a;
  state.scale_image = init.b;
  for (auto& t : state.tracks) t.has_point = false;
  triangulate_missing(state, check_with(options, options.filter_px.front()));
  BundleOptions ba = options.bundle;
  ba.refine_focal = false;  // two views cannot tell focal length from depth
  ba.refine_distortion = false;
  bundle_adjust(state, ba);
  filter_reprojection(state, options.filter_px.front(), 0.0);

  int ba_mark = 2;
  register_remaining(state, options, &ba_mark);

  IncrementalReport refined = refine_until_stable(state, options, &ba_mark);
  refined.init_a = report.init_a;
  refined.init_b = report.init_b;
  refined.init_inliers = report.init_inliers;
  refined.init_median_angle_deg = report.init_median_angle_deg;
  return refined;
}

IncrementalReport refit_with_tracks(SfmState& state, std::vector<SfmTrack> tracks, const IncrementalOptions& options) {
  state.tracks = std::move(tracks);
  for (auto& t : state.tracks) t.has_point = false;
  triangulate_missing(state, check_with(options, options.filter_px.front()));
  int registered = 0;
  for (const auto& p : state.poses) registered += p.registered;
  int ba_mark = std::max(2, registered);
  return refine_until_stable(state, options, &ba_mark);
}

IncrementalReport extend_with_tracks(SfmState& state, std::vector<SfmTrack> tracks, const IncrementalOptions& options) {
  for (auto& t : tracks) t.has_point = false;
  state.tracks.insert(state.tracks.end(), std::make_move_iterator(tracks.begin()),
                      std::make_move_iterator(tracks.end()));
  triangulate_missing(state, check_with(options, options.filter_px.front()));
  int registered = 0;
  for (const auto& p : state.poses) registered += p.registered;
  int ba_mark = std::max(2, registered);
  return refine_until_stable(state, options, &ba_mark);
}

}  // namespace prism3d::sfm
