// `prism3d bench init SCENE...`: initialization methods against the ground-truth poses of synth
// scene folders: registered images, points, track length, reprojection error, Sim(3)-aligned
// camera-centre RMSE relative to the GT scene radius, rotation errors, pass/fail, seconds. The
// headline reference is each exposure's mean pose (gt/subframes.txt), the pose a blurry image
// shows; the mid-exposure pose (gt/sparse) is scored beside it, and is the headline only where a
// scene has no sub-frames. One JSON line per scene and method, then a readable table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "app/args.hpp"
#include "app/commands/gt_poses.hpp"
#include "app/commands/init_options.hpp"
#include "core/common/error.hpp"
#include "core/eval/pose_error.hpp"
#include "core/io/colmap_model.hpp"
#include "core/sfm/blur_paths_file.hpp"
#include "core/sfm/initialize.hpp"
#include "core/train/dataset.hpp"

namespace prism3d::app {
namespace {
namespace fs = std::filesystem;

struct Row {
  std::string scene, method, error;
  int registered = 0, total = 0;
  size_t points = 0;
  double track_length = 0, reproj_px = 0, ape_rel = NAN, rot_mean = NAN, rot_max = NAN, rot_aligned = NAN;
  double seconds = 0, focal = 0;
  int working_side = 0;          // builtin: longest side of the working images (px)
  double presmooth = 0;          // builtin: low-pass sigma of the model kept (working px)
  bool fine_refit = false;       // builtin: refit with full-resolution flow tracks
  bool blur_paths = false;       // builtin: blur-equalised flow
  int feature_tracks = 0;        // builtin: SIFT tracks added
  bool wide_steps = false;       // builtin: the views are far apart (an orbit's wide steps)
  bool neighbours_only = false;  // builtin: ... and the model kept paired only neighbouring views
  // With gt/subframes.txt: the same errors against each exposure's mean pose, and the APE of those
  // mean poses against the mid-exposure GT, the floor of any method giving one pose per image.
  double ape_mean_rel = NAN, rot_mean_mean = NAN, rot_mean_max = NAN, ape_floor_rel = NAN;
  // The headline: against the exposure means where the scene has them, else the mid-exposure poses.
  std::string reference;
  double headline_ape = NAN, headline_rot_max = NAN;
  bool pass = false;  // every view registered, headline APE and max rotation error within the limits
};

// What a model must reach to pass (--pass-ape, --pass-rot).
struct PassLimits {
  double ape_rel = 0.02;
  double rot_max_deg = 2.0;
};

using NamedPoses = std::vector<std::pair<std::string, Eigen::Matrix4d>>;  // camera-to-world

// What every method of a scene is judged against, read once per scene.
struct GtPoses {
  std::map<std::string, Eigen::Matrix4d> mid;            // gt/sparse: the mid-exposure poses
  std::map<std::string, Eigen::Matrix4d> exposure_mean;  // eval::mean_pose of gt/subframes.txt
  double radius = 0;       // of all GT training cameras, so a model that drops images is not judged
                           // on a smaller scene
  double floor_rel = NAN;  // exposure-mean poses against the mid-exposure ones
};

struct Matched {
  std::vector<std::string> names;
  std::vector<Eigen::Matrix4d> est, ref;
};

Matched match_by_name(const NamedPoses& est, const std::map<std::string, Eigen::Matrix4d>& ref) {
  Matched m;
  for (const auto& [name, T] : est) {
    const auto it = ref.find(name);
    if (it == ref.end()) continue;
    m.names.push_back(name), m.est.push_back(T), m.ref.push_back(it->second);
  }
  return m;
}

// Sim(3) APE / radius (NaN under 3 pairs).
double relative_ape(const Matched& m, double radius) {
  if (m.est.size() < 3 || !(radius > 0)) return NAN;
  return eval::compute_ape(m.est, m.ref, eval::AlignMode::kSim3).translation.rmse / radius;
}

// Relative APE and rotation errors (after the centres' Sim(3)) of `m`; false under 3 pairs.
bool pose_errors(const Matched& m, double radius, double* ape_rel, double* rot_mean, double* rot_max,
                 eval::ApeResult* full = nullptr) {
  if (m.est.size() < 3 || !(radius > 0)) return false;
  const eval::ApeResult ape = eval::compute_ape(m.est, m.ref, eval::AlignMode::kSim3);
  *ape_rel = ape.translation.rmse / radius;
  *rot_mean = ape.rotation_deg.mean;
  *rot_max = ape.rotation_deg.max;
  if (full) *full = ape;
  return true;
}

GtPoses load_gt_poses(const fs::path& scene, const io::ColmapModel& gt) {
  GtPoses g;
  g.mid = gt_mid_poses(gt);
  std::vector<Eigen::Vector3d> centres;
  for (const auto& [name, T] : g.mid) centres.push_back(T.topRightCorner<3, 1>());
  g.radius = eval::scene_radius(centres);
  g.exposure_mean = gt_exposure_mean_poses(scene);
  if (g.exposure_mean.empty()) return g;
  const NamedPoses means(g.exposure_mean.begin(), g.exposure_mean.end());
  g.floor_rel = relative_ape(match_by_name(means, g.mid), g.radius);
  return g;
}

// Pose errors of `model` against the GT poses, matched by image name.
// and the headline figures and pass/fail.
void fill_pose_errors(Row& row, const io::ColmapModel& model, const GtPoses& gt, const PassLimits& limits,
                      bool verbose) {
  NamedPoses poses;
  for (const auto& [id, img] : model.images) poses.emplace_back(img.name, train::c2w_from_colmap(img.qvec, img.tvec));
  const bool have_means = !gt.exposure_mean.empty();
  if (have_means) {
    pose_errors(match_by_name(poses, gt.exposure_mean), gt.radius, &row.ape_mean_rel, &row.rot_mean_mean,
                &row.rot_mean_max);
    row.ape_floor_rel = gt.floor_rel;
  }
  const Matched m = match_by_name(poses, gt.mid);
  eval::ApeResult ape;
  if (pose_errors(m, gt.radius, &row.ape_rel, &row.rot_mean, &row.rot_max, &ape))
    row.rot_aligned = ape.rotation_aligned_deg.mean;
  row.headline_ape = have_means ? row.ape_mean_rel : row.ape_rel;
  row.headline_rot_max = have_means ? row.rot_mean_max : row.rot_max;
  row.pass =
      row.registered == row.total && row.headline_ape <= limits.ape_rel && row.headline_rot_max <= limits.rot_max_deg;
  if (m.est.size() < 3 || !(gt.radius > 0)) return;
  for (size_t i = 0; verbose && i < m.est.size(); ++i) {
    const Eigen::Matrix4d T = ape.alignment.apply_pose(m.est[i]);
    const Eigen::Matrix3d rel_est = m.est[i].topLeftCorner<3, 3>().transpose() * m.est[0].topLeftCorner<3, 3>();
    const Eigen::Matrix3d rel_gt = m.ref[i].topLeftCorner<3, 3>().transpose() * m.ref[0].topLeftCorner<3, 3>();
    std::fprintf(stderr, "  relative rotation to %s: est %.2f gt %.2f deg, error %.3f\n", m.names[0].c_str(),
                 eval::rotation_error_deg(rel_est, Eigen::Matrix3d::Identity()),
                 eval::rotation_error_deg(rel_gt, Eigen::Matrix3d::Identity()),
                 eval::rotation_error_deg(rel_est, rel_gt));
    std::fprintf(stderr, "  %s: centre error %.4f (radius %.3f), rotation error %.3f deg\n", m.names[i].c_str(),
                 (T.topRightCorner<3, 1>() - m.ref[i].topRightCorner<3, 1>()).norm(), gt.radius,
                 eval::rotation_error_deg(T.topLeftCorner<3, 3>(), m.ref[i].topLeftCorner<3, 3>()));
  }
}

std::string json_number(double v, const char* fmt = "%.6g") {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// The headline (reference, pass, its APE and rotation errors) first; the mid-exposure figures keep
// their names (ape_rmse_rel, rot_err_*), the exposure-mean ones are *_exposure_mean_*.
void print_json(const Row& r) {
  std::printf(
      "{\"bench\":\"init\",\"scene\":%s,\"method\":%s,\"registered\":%d,\"total\":%d,\"reference\":%s,"
      "\"pass\":%s,\"ape_exposure_mean_rel\":%s,\"rot_err_exposure_mean_mean_deg\":%s,"
      "\"rot_err_exposure_mean_max_deg\":%s,\"ape_rmse_rel\":%s,\"rot_err_mean_deg\":%s,\"rot_err_max_deg\":%s,"
      "\"rot_err_aligned_mean_deg\":%s,\"ape_floor_rel\":%s,\"points\":%zu,\"mean_track_length\":%s,"
      "\"mean_reprojection_error_px\":%s,\"focal_px\":%s,"
      "\"working_side_px\":%d,\"presmooth_px\":%s,\"fine_refit\":%s,\"blur_paths\":%s,\"feature_tracks\":%d,"
      "\"wide_steps\":%s,\"neighbours_only\":%s,\"seconds\":%s%s}\n",
      json_string(r.scene).c_str(), json_string(r.method).c_str(), r.registered, r.total,
      json_string(r.reference).c_str(), r.pass ? "true" : "false", json_number(r.ape_mean_rel).c_str(),
      json_number(r.rot_mean_mean).c_str(), json_number(r.rot_mean_max).c_str(), json_number(r.ape_rel).c_str(),
      json_number(r.rot_mean).c_str(), json_number(r.rot_max).c_str(), json_number(r.rot_aligned).c_str(),
      json_number(r.ape_floor_rel).c_str(), r.points, json_number(r.track_length).c_str(),
      json_number(r.reproj_px).c_str(), json_number(r.focal).c_str(), r.working_side, json_number(r.presmooth).c_str(),
      r.fine_refit ? "true" : "false", r.blur_paths ? "true" : "false", r.feature_tracks,
      r.wide_steps ? "true" : "false", r.neighbours_only ? "true" : "false", json_number(r.seconds, "%.2f").c_str(),
      r.error.empty() ? "" : (",\"error\":" + json_string(r.error)).c_str());
  std::fflush(stdout);
}

std::string cell(double v, const char* fmt) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

int bench_init(Args& a) {
  std::vector<std::string> scenes(a.positionals().begin() + 1, a.positionals().end());
  const std::vector<std::string> methods = a.get_list("methods", "builtin,colmap");
  sfm::InitOptions base;
  add_init_options(a, base);
  const std::string out_dir = a.get_or("out", "");
  // import: a model folder relative to each scene (e.g. gt/sparse as a check of the metrics).
  const std::string import_rel = a.get_or("model", "");
  const bool verbose = a.flag("verbose");
  PassLimits limits;
  limits.ape_rel = a.get_double("pass-ape", 100 * limits.ape_rel) / 100;
  limits.rot_max_deg = a.get_double("pass-rot", limits.rot_max_deg);
  // A diagnostic: what blur-equalised flow gives with the true blur (core/sfm/cross_blur.hpp).
  const bool gt_paths = a.flag("gt-blur-paths");
  // ... or with paths from a file SCENE/REL (an estimator's; core/sfm/blur_paths_file.hpp).
  const std::string paths_rel = a.get_or("blur-paths", "");
  a.finish();
  if (scenes.empty()) throw UsageError("bench init: give at least one scene folder");
  base.quiet = !verbose;
  for (const auto& m : methods) sfm::parse_init_method(m);

  std::vector<Row> rows;
  for (const std::string& scene : scenes) {
    const fs::path gt_dir = fs::path(scene) / "gt" / "sparse";
    if (!io::is_colmap_model_dir(gt_dir)) throw Error(scene + ": no ground-truth model in " + gt_dir.string());
    const io::ColmapModel gt_model = io::read_colmap_model(gt_dir);
    const GtPoses gt = load_gt_poses(scene, gt_model);
    std::vector<sfm::BlurPath> blur_paths;
    if (gt_paths || !paths_rel.empty()) {
      std::vector<std::string> names;
      for (const auto& p : sfm::scene_image_paths(scene)) names.push_back(p.filename().string());
      blur_paths =
          gt_paths ? gt_blur_paths(scene, gt_model, names) : sfm::read_blur_paths(fs::path(scene) / paths_rel, names);
    }
    for (const std::string& method : methods) {
      Row row;
      row.scene = fs::path(scene).filename().string();
      if (row.scene.empty()) row.scene = fs::path(scene).parent_path().filename().string();
      row.method = method;
      row.reference = gt.exposure_mean.empty() ? "mid_exposure" : "exposure_mean";
      row.total = static_cast<int>(sfm::scene_image_paths(scene).size());
      sfm::InitOptions o = base;
      o.method = sfm::parse_init_method(method);
      if (!import_rel.empty()) o.import.model = fs::path(scene) / import_rel;
      if (o.method == sfm::InitMethod::kBuiltin) o.flow.blur_paths = blur_paths;
      try {
        const sfm::InitResult r = sfm::initialize(scene, o);
        row.registered = static_cast<int>(r.model.images.size());
        row.points = r.model.points.size();
        size_t obs = 0;
        for (const auto& [id, p] : r.model.points) obs += p.track.size();
        row.track_length = row.points ? double(obs) / row.points : 0;
        row.reproj_px = r.stats.mean_reprojection_error_px;
        row.focal = r.stats.focal_px;
        row.working_side = r.stats.working_side_px;
        row.presmooth = r.stats.presmooth_px;
        row.fine_refit = r.stats.fine_refit;
        row.blur_paths = r.stats.blur_paths;
        row.feature_tracks = r.stats.feature_tracks;
        row.wide_steps = r.stats.wide_steps;
        row.neighbours_only = r.stats.neighbours_only;
        row.seconds = r.stats.seconds;
        fill_pose_errors(row, r.model, gt, limits, verbose);
        if (!out_dir.empty()) {
          const fs::path dir = fs::path(out_dir) / (row.scene + "_" + method);
          io::write_colmap_model_binary(r.model, dir);
        }
      } catch (const std::exception& e) {
        row.error = e.what();
      }
      print_json(row);
      rows.push_back(row);
    }
  }
  // APE% / rot_max: the headline, against the exposure-mean poses (ref "mean") or, without
  // gt/subframes.txt, the mid-exposure ones (ref "mid"); pass: every view registered and both
  // within --pass-ape / --pass-rot. mid APE% / rot_mean / rot_max: against the mid-exposure GT;
  // rot_al: the rotation aligned on its own; floor%: the exposure means against the mid-exposure GT.
  // Rotation errors are taken after the centres' Sim(3).
  std::printf("\n%-16s %-8s %7s %4s %4s %8s %8s | %8s %8s %8s %7s %7s | %6s %6s %6s %8s\n", "scene", "method", "reg",
              "ref", "pass", "APE%", "rot_max", "mid APE%", "rot_mean", "rot_max", "rot_al", "floor%", "points",
              "track", "reproj", "seconds");
  for (const Row& r : rows)
    std::printf("%-16s %-8s %3d/%-3d %4s %4s %8s %8s | %8s %8s %8s %7s %7s | %6zu %6s %6s %8.1f%s\n", r.scene.c_str(),
                r.method.c_str(), r.registered, r.total, r.reference == "exposure_mean" ? "mean" : "mid",
                r.pass ? "yes" : "no", cell(100 * r.headline_ape, "%.3f").c_str(),
                cell(r.headline_rot_max, "%.3f").c_str(), cell(100 * r.ape_rel, "%.3f").c_str(),
                cell(r.rot_mean, "%.3f").c_str(), cell(r.rot_max, "%.3f").c_str(), cell(r.rot_aligned, "%.3f").c_str(),
                cell(100 * r.ape_floor_rel, "%.3f").c_str(), r.points, cell(r.track_length, "%.2f").c_str(),
                cell(r.reproj_px, "%.3f").c_str(), r.seconds, r.error.empty() ? "" : "  (failed)");
  return 0;
}

}  // namespace prism3d::app
