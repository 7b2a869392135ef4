// Ground-truth poses of synth scene folders for the benchmarks.
#include "app/commands/gt_poses.hpp"

#include <algorithm>
#include <vector>

#include "core/common/error.hpp"
#include "core/eval/pose_error.hpp"
#include "core/io/scene.hpp"
#include "core/train/dataset.hpp"

namespace prism3d::app {

std::map<std::string, Eigen::Matrix4d> gt_mid_poses(const io::ColmapModel& gt) {
  std::map<std::string, Eigen::Matrix4d> out;
  for (const auto& [id, img] : gt.images) out[img.name] = train::c2w_from_colmap(img.qvec, img.tvec);
  return out;
}

std::map<std::string, Eigen::Matrix4d> gt_exposure_mean_poses(const std::filesystem::path& scene) {
  std::map<std::string, Eigen::Matrix4d> out;
  const std::filesystem::path file = scene / "gt" / "subframes.txt";
  if (!std::filesystem::exists(file)) return out;
  for (const auto& [name, subs] : io::read_subframes(file)) {
    std::vector<Eigen::Matrix4d> poses;
    for (const auto& sp : subs) poses.push_back(sp.c2w);
    if (!poses.empty()) out[name] = eval::mean_pose(poses);
  }
  return out;
}

std::vector<sfm::BlurPath> gt_blur_paths(const std::filesystem::path& scene, const io::ColmapModel& gt,
                                         const std::vector<std::string>& names) {
  const std::filesystem::path file = scene / "gt" / "subframes.txt";
  if (!std::filesystem::exists(file)) throw Error(file.string() + ": missing (needed for --gt-blur-paths)");
  if (gt.cameras.empty() || gt.cameras.begin()->second.params.size() < 3)
    throw Error(scene.string() + ": the GT model has no camera");
  const auto& cam = gt.cameras.begin()->second;
  const auto& q = cam.params;  // PINHOLE fx fy cx cy, or SIMPLE_* f cx cy ...
  const bool pinhole = cam.model == math::CameraModel::kPinhole;
  const double fx = q[0], fy = pinhole ? q[1] : q[0], cx = pinhole ? q[2] : q[1], cy = pinhole ? q[3] : q[2];
  const auto subframes = io::read_subframes(file);
  std::vector<sfm::BlurPath> paths;
  for (const std::string& name : names) {
    const auto it = subframes.find(name);
    if (it == subframes.end() || it->second.empty()) throw Error(file.string() + ": no sub-frames for " + name);
    const auto& subs = it->second;
    const size_t m = subs.size();
    std::vector<std::vector<float>> dx(m), dy(m);
    std::vector<Eigen::Vector2d> uv(m);
    for (const auto& [id, p] : gt.points) {
      bool ok = true;
      for (size_t j = 0; j < m && ok; ++j) {
        const Eigen::Matrix3d R = subs[j].c2w.topLeftCorner<3, 3>();  // rigid: world -> camera is R^T (X - t)
        const Eigen::Vector3d x = R.transpose() * (p.xyz - subs[j].c2w.topRightCorner<3, 1>());
        ok = x.z() > 1e-3;
        if (ok) uv[j] = {fx * x.x() / x.z() + cx, fy * x.y() / x.z() + cy};
      }
      if (!ok) continue;
      const Eigen::Vector2d mid = uv[m / 2];
      if (mid.x() < 0 || mid.y() < 0 || mid.x() > double(cam.width) || mid.y() > double(cam.height)) continue;
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (const auto& v : uv) c += v;
      c /= double(m);
      for (size_t j = 0; j < m; ++j)
        dx[j].push_back(float(uv[j].x() - c.x())), dy[j].push_back(float(uv[j].y() - c.y()));
    }
    if (dx[0].empty()) throw Error(scene.string() + ": no GT point in view " + name);
    auto median = [](std::vector<float>& v) {
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v[v.size() / 2];
    };
    sfm::BlurPath path;
    for (size_t j = 0; j < m; ++j) path.emplace_back(median(dx[j]), median(dy[j]));
    paths.push_back(sfm::centred(std::move(path)));
  }
  return paths;
}

}  // namespace prism3d::app
