// Ground-truth poses of synth scene folders for the benchmarks.
#include "app/commands/gt_poses.hpp"

#include <vector>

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

}  // namespace prism3d::app
