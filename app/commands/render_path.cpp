#include "app/commands/render_path.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "app/args.hpp"
#include "core/common/error.hpp"
#include "core/common/progress.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/flythrough.hpp"
#include "core/io/ply.hpp"
#include "core/io/tum.hpp"
#include "core/math/camera_path.hpp"
#include "core/math/render_camera.hpp"
#include "core/math/undistort.hpp"

namespace prism3d::app {
namespace fs = std::filesystem;

namespace {

Eigen::Matrix4d camera_to_world(const io::ColmapImage& im) {
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.topLeftCorner<3, 3>() =
      Eigen::Quaterniond(im.qvec[0], im.qvec[1], im.qvec[2], im.qvec[3]).normalized().toRotationMatrix();
  V.topRightCorner<3, 1>() = im.tvec;
  return V.inverse();
}

// The views to follow, in name order: a run's optimised mid-exposure poses (trajectories.tum,
// the pose nearest u = 0.5 of each image), else the COLMAP model's.
std::vector<Eigen::Matrix4d> key_poses(const FlythroughOptions& o, const io::ColmapModel& model) {
  std::map<std::string, Eigen::Matrix4d> by_name;
  const fs::path tum = o.input / "trajectories.tum";
  if (o.camera_dir.empty() && fs::is_directory(o.input) && fs::exists(tum)) {
    const io::TumFile file = io::read_tum(tum);
    std::map<int, std::pair<double, Eigen::Matrix4d>> mid;  // image -> (|u - 0.5|, pose)
    for (const auto& p : file.poses) {
      const int k = p.section >= 0 ? p.section : int(std::floor(p.t + 1e-9));
      const double off = std::abs(p.t - k - 0.5);
      auto it = mid.find(k);
      if (it == mid.end() || off < it->second.first) mid[k] = {off, p.T_wc};
    }
    for (const auto& [k, p] : mid) {
      auto name = file.section_names.find(k);
      char fallback[32];
      std::snprintf(fallback, sizeof fallback, "%08d", k);
      by_name[name != file.section_names.end() ? name->second : fallback] = p.second;
    }
  } else {
    for (const auto& [id, im] : model.images) by_name[im.name] = camera_to_world(im);
  }
  std::vector<Eigen::Matrix4d> keys;
  for (const auto& [name, T] : by_name) keys.push_back(T);
  return keys;
}

}  // namespace

fs::path scene_ply(const fs::path& in) {
  if (fs::is_directory(in)) {
    const fs::path p = in / "point_cloud.ply";
    if (!fs::exists(p)) throw Error(in.string() + ": no point_cloud.ply (is it a finished run folder?)");
    return p;
  }
  if (!fs::exists(in)) throw Error(in.string() + ": no such file or run folder");
  return in;
}

// COLMAP stores intrinsics at the resolution the model was made at; --size rescales them.
math::CameraIntrinsics scaled_intrinsics(math::CameraIntrinsics pinhole, int width, int height) {
  if (width <= 0) return pinhole;
  const double sx = static_cast<double>(width) / pinhole.width, sy = static_cast<double>(height) / pinhole.height;
  auto& p = pinhole.params;
  if (pinhole.model == math::CameraModel::kSimplePinhole) {
    if (std::abs(sx - sy) > 1e-2) throw UsageError("--size changes the aspect ratio of a SIMPLE_PINHOLE camera");
    pinhole.model = math::CameraModel::kPinhole;
    p = {p[0] * sx, p[0] * sy, p[1] * sx, p[2] * sy};
  } else {
    p = {p[0] * sx, p[1] * sy, p[2] * sx, p[3] * sy};
  }
  pinhole.width = static_cast<std::uint64_t>(width);
  pinhole.height = static_cast<std::uint64_t>(height);
  return pinhole;
}

io::VideoResult render_flythrough(const FlythroughOptions& o) {
  if (o.frames < 1) throw UsageError("--frames must be >= 1");
  if (o.sh_degree < 0 || o.sh_degree > 3) throw UsageError("--sh-degree must be 0..3");
  if (!(o.fps > 0)) throw UsageError("--fps must be positive");
  const bool is_run = fs::is_directory(o.input);
  if (o.camera_dir.empty() && !is_run)
    throw UsageError("--path on a PLY needs --camera COLMAP_MODEL (a run folder has its own poses)");
  const fs::path model_dir = o.camera_dir.empty() ? o.input / "sparse" : o.camera_dir;
  if (!io::is_colmap_model_dir(model_dir))
    throw Error(model_dir.string() + ": no COLMAP model (cameras and images) for the path's intrinsics");
  io::PlyGaussians ply = io::read_gaussian_ply(scene_ply(o.input));
  const io::ColmapModel model = io::read_colmap_model(model_dir);
  if (model.cameras.empty()) throw Error(model_dir.string() + ": the model has no cameras");
  const std::vector<Eigen::Matrix4d> keys = key_poses(o, model);
  if (keys.empty()) throw Error(model_dir.string() + ": no poses to follow");

  // A video's size must be even (H.264 4:2:0): rounded down, intrinsics rescaled to match.
  math::CameraIntrinsics pinhole = math::undistorted_pinhole(model.cameras.begin()->second);
  int w = o.width > 0 ? o.width : int(pinhole.width), h = o.height > 0 ? o.height : int(pinhole.height);
  if (io::is_video_file(o.out)) w &= ~1, h &= ~1;
  if (w < 2 || h < 2) throw UsageError("--size: too small for a video");
  pinhole = scaled_intrinsics(pinhole, w, h);

  std::vector<Eigen::Matrix4d> poses;
  if (o.path == CameraPathKind::kInterpolate) {
    poses = math::interpolate_poses(keys, o.frames);
  } else {
    const math::CameraRig rig = math::analyse_cameras(keys, ply.gaussians.means);
    poses = math::orbit_poses(rig, keys, o.frames);
    if (!o.quiet)
      std::fprintf(stderr, "render: cameras %s the scene; orbit around (%.3f, %.3f, %.3f)\n",
                   rig.layout == math::CameraLayout::kInside    ? "inside"
                   : rig.layout == math::CameraLayout::kForward ? "facing"
                                                                : "around",
                   rig.centre.x(), rig.centre.y(), rig.centre.z());
  }

  std::vector<render::Camera> cameras;
  cameras.reserve(poses.size());
  for (const Eigen::Matrix4d& T_wc : poses) {
    const Eigen::Matrix4d V = T_wc.inverse();
    const Eigen::Quaterniond q(Eigen::Matrix3d(V.topLeftCorner<3, 3>()));
    cameras.push_back(
        math::to_render_camera(pinhole, Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()), V.topRightCorner<3, 1>()));
  }
  io::FlythroughRenderOptions ropt;
  ropt.sh_degree = std::min(o.sh_degree, ply.sh_degree);
  ropt.fps = o.fps;
  ropt.backend = o.backend;
  ropt.threads = o.threads;
  Progress bar("render", o.frames, o.quiet);
  const io::VideoResult res =
      io::write_flythrough(ply.gaussians, cameras, o.out, ropt, [&](int done) { bar.update(done); });
  bar.finish();
  if (!res.video && io::is_video_file(o.out))
    std::fprintf(stderr,
                 "render: no video codec opened for %s (tried avc1, mp4v; OpenCV without FFmpeg?): wrote %d PNG "
                 "frames to %s instead\n",
                 o.out.string().c_str(), res.frames, res.frames_dir.string().c_str());
  return res;
}

}  // namespace prism3d::app
