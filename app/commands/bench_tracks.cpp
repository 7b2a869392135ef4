// `prism3d bench tracks SCENE...`: the builtin SfM's tracks held against the GT poses of synth
// scene folders, to tell track errors from reconstruction errors. Per scene and track source
// (DIS flow to half resolution, the default tracking; to full resolution, the fine refit's; the
// SIFT feature tracks, alone or with either flow; the JSON field `flow` names the source):
// the reprojection residuals of every track triangulated at the GT poses, and where the builtin's
// own refinement stage (bundle adjustment and filtering, as after registration) takes the model
// when it starts at the GT poses: if that model is far from GT, no better search can help, the
// tracks themselves point elsewhere.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "app/args.hpp"
#include "app/commands/gt_poses.hpp"
#include "app/commands/init_options.hpp"
#include "core/common/error.hpp"
#include "core/eval/pose_error.hpp"
#include "core/io/colmap_model.hpp"
#include "core/math/so3.hpp"
#include "core/sfm/geometry.hpp"
#include "core/sfm/incremental.hpp"
#include "core/sfm/initialize.hpp"
#include "core/train/dataset.hpp"

namespace prism3d::app {
namespace {
namespace fs = std::filesystem;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * v.size()));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

struct Row {
  std::string scene, flow;
  size_t tracks = 0, observations = 0;
  double median_px = NAN, p90_px = NAN;  // full-resolution px
  int refit_registered = 0, refit_observations = 0;
  double refit_error_px = NAN, refit_ape_rel = NAN, refit_rot_deg = NAN, refit_focal = NAN, gt_focal = NAN;
};

// The tracks of a COLMAP model (points3D) whose images are named as the scene's, at full resolution:
// holds another SfM's correspondences against the same refinement.
sfm::BuiltinTracks model_tracks(const fs::path& dir, const std::vector<std::string>& names,
                                const std::vector<io::Image>& images) {
  const io::ColmapModel model = io::read_colmap_model(dir);
  std::map<std::uint32_t, int> index_of;
  for (const auto& [id, im] : model.images) {
    const auto it = std::find(names.begin(), names.end(), im.name);
    if (it == names.end()) throw Error(dir.string() + ": image '" + im.name + "' is not in the scene");
    index_of[id] = static_cast<int>(it - names.begin());
  }
  sfm::BuiltinTracks t;
  t.width = images.front().width;
  t.height = images.front().height;
  for (const auto& [pid, p] : model.points) {
    sfm::SfmTrack track;
    for (const auto& el : p.track) {
      const io::ColmapImage& im = model.images.at(el.image_id);
      const math::CameraIntrinsics& cam = model.cameras.at(im.camera_id);
      sfm::SfmObservation ob;
      ob.image = index_of.at(el.image_id);
      // A model made at another resolution: its pixels scale to the images' (COLMAP's corner origin).
      ob.xy = im.xys.at(el.point2d_idx)
                  .cwiseProduct(Eigen::Vector2d(double(t.width) / cam.width, double(t.height) / cam.height));
      track.obs.push_back(ob);
    }
    std::sort(track.obs.begin(), track.obs.end(), [](const auto& a, const auto& b) { return a.image < b.image; });
    const bool one_per_image = std::adjacent_find(track.obs.begin(), track.obs.end(), [](const auto& a, const auto& b) {
                                 return a.image == b.image;
                               }) == track.obs.end();
    if (one_per_image) t.tracks.push_back(std::move(track));
  }
  return t;
}

sfm::BuiltinTracks tracks_of(const std::string& source, const std::vector<io::Image>& images,
                             const std::vector<std::string>& names, const sfm::InitOptions& o) {
  if (source.rfind("model:", 0) == 0) return model_tracks(source.substr(6), names, images);
  if (source == "half" || source == "full") return sfm::builtin_tracks(images, o, source == "full");
  if (source == "sift") return sfm::builtin_feature_tracks(images, o);
  sfm::BuiltinTracks t = sfm::builtin_tracks(images, o, source == "full+sift");
  sfm::BuiltinTracks f = sfm::builtin_feature_tracks(images, o);
  t.tracks.insert(t.tracks.end(), f.tracks.begin(), f.tracks.end());
  return t;
}

Row measure(const std::string& scene, const std::string& source, const std::vector<io::Image>& images,
            const std::vector<std::string>& names, const std::vector<Eigen::Matrix4d>& gt,
            const math::CameraIntrinsics& cam, const sfm::InitOptions& o) {
  Row row;
  row.scene = fs::path(scene).filename().string();
  row.flow = source;
  sfm::BuiltinTracks bt = tracks_of(source, images, names, o);
  const double s = 0.5 * (bt.sx + bt.sy);
  sfm::SfmState state;
  state.camera.width = bt.width;
  state.camera.height = bt.height;
  state.camera.f = cam.params.at(0) / s;
  state.camera.cx = bt.width / 2.0;
  state.camera.cy = bt.height / 2.0;
  row.gt_focal = cam.params.at(0);
  state.poses.resize(gt.size());
  for (size_t i = 0; i < gt.size(); ++i) {
    const Eigen::Matrix3d R = gt[i].topLeftCorner<3, 3>().transpose();  // world -> camera
    state.poses[i].rotation = math::so3_log<double>(R);
    state.poses[i].translation = -R * gt[i].topRightCorner<3, 1>();
    state.poses[i].registered = true;
  }
  std::vector<double> residuals;
  const sfm::TriangulationCheck any{0.0, std::numeric_limits<double>::infinity()};
  for (sfm::SfmTrack track : bt.tracks) {
    if (track.obs.size() < 3 || !sfm::triangulate_track(state, track, any)) continue;
    ++row.tracks;
    for (const auto& ob : track.obs) residuals.push_back(sfm::reprojection_error(state, track, ob) * s);
  }
  row.observations = residuals.size();
  row.median_px = quantile(residuals, 0.5);
  row.p90_px = quantile(residuals, 0.9);

  const sfm::IncrementalReport r = sfm::refit_with_tracks(state, std::move(bt.tracks), sfm::IncrementalOptions{});
  row.refit_registered = r.registered;
  row.refit_observations = r.observations;
  row.refit_error_px = r.mean_error_px * s;
  row.refit_focal = state.camera.f * s;
  std::vector<Eigen::Matrix4d> est, ref;
  for (size_t i = 0; i < gt.size(); ++i) {
    if (!state.poses[i].registered) continue;
    const Eigen::Vector4d q = math::rotation_to_quaternion<double>(math::so3_exp<double>(state.poses[i].rotation));
    est.push_back(train::c2w_from_colmap(q, state.poses[i].translation));
    ref.push_back(gt[i]);
  }
  if (est.size() >= 3) {
    const eval::ApeResult ape = eval::compute_ape(est, ref, eval::AlignMode::kSim3);
    row.refit_ape_rel = ape.relative_rmse;
    row.refit_rot_deg = ape.rotation_deg.mean;
  }
  return row;
}

}  // namespace

int bench_tracks(Args& a) {
  std::vector<std::string> scenes(a.positionals().begin() + 1, a.positionals().end());
  sfm::InitOptions o;
  add_init_options(a, o);
  o.quiet = true;
  const std::string against = a.get_or("gt", "mean");
  const std::vector<std::string> sources = a.get_list("tracks", "half,full");
  a.finish();
  if (scenes.empty()) throw UsageError("bench tracks: give at least one scene folder");
  if (against != "mid" && against != "mean") throw UsageError("--gt must be mean or mid");
  for (const auto& src : sources)
    if (src != "half" && src != "full" && src != "sift" && src != "half+sift" && src != "full+sift" &&
        src.rfind("model:", 0) != 0)
      throw UsageError("--tracks: expected a list of half, full, sift, half+sift, full+sift, model:DIR; got '" + src +
                       "'");

  std::vector<Row> rows;
  for (const std::string& scene : scenes) {
    const fs::path gt_dir = fs::path(scene) / "gt" / "sparse";
    if (!io::is_colmap_model_dir(gt_dir)) throw Error(scene + ": no ground-truth model in " + gt_dir.string());
    const io::ColmapModel model = io::read_colmap_model(gt_dir);
    if (model.cameras.empty()) throw Error(gt_dir.string() + ": no camera");
    std::map<std::string, Eigen::Matrix4d> by_name = gt_mid_poses(model);
    if (against == "mean") {
      const auto means = gt_exposure_mean_poses(scene);
      if (means.empty()) throw Error(scene + ": --gt mean needs gt/subframes.txt");
      for (const auto& [name, T] : means)
        if (by_name.count(name)) by_name[name] = T;
    }
    std::vector<io::Image> images;
    std::vector<std::string> names;
    std::vector<Eigen::Matrix4d> gt;
    for (const auto& p : sfm::scene_image_paths(scene)) {
      const auto it = by_name.find(p.filename().string());
      if (it == by_name.end()) throw Error(p.string() + ": not in " + gt_dir.string());
      images.push_back(io::read_image(p));
      names.push_back(p.filename().string());
      gt.push_back(it->second);
    }
    for (const std::string& source : sources) {
      const Row r = measure(scene, source, images, names, gt, model.cameras.begin()->second, o);
      std::printf(
          "{\"bench\":\"tracks\",\"scene\":\"%s\",\"flow\":\"%s\",\"gt\":\"%s\",\"tracks\":%zu,\"observations\":%zu,"
          "\"residual_median_px\":%.4f,\"residual_p90_px\":%.4f,\"refit_registered\":%d,\"refit_observations\":%d,"
          "\"refit_mean_error_px\":%.4f,\"refit_ape_rel\":%.5f,\"refit_rot_mean_deg\":%.4f,\"refit_focal_px\":%.2f,"
          "\"gt_focal_px\":%.2f}\n",
          r.scene.c_str(), r.flow.c_str(), against.c_str(), r.tracks, r.observations, r.median_px, r.p90_px,
          r.refit_registered, r.refit_observations, r.refit_error_px, r.refit_ape_rel, r.refit_rot_deg, r.refit_focal,
          r.gt_focal);
      std::fflush(stdout);
      rows.push_back(r);
    }
  }
  std::printf("\n%-14s %9s %6s %8s %8s | %5s %6s %7s %9s %8s %8s\n", "scene", "flow", "tracks", "med px", "p90 px",
              "reg", "obs", "err px", "APE/rad%", "rot deg", "focal");
  for (const auto& r : rows)
    std::printf("%-14s %9s %6zu %8.3f %8.3f | %5d %6d %7.3f %9.3f %8.3f %8.1f\n", r.scene.c_str(), r.flow.c_str(),
                r.tracks, r.median_px, r.p90_px, r.refit_registered, r.refit_observations, r.refit_error_px,
                100 * r.refit_ape_rel, r.refit_rot_deg, r.refit_focal);
  return 0;
}

}  // namespace prism3d::app
