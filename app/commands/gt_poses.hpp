#pragma once
// Ground-truth camera poses of a synth scene folder, by image name, for the benchmarks that
// judge poses (`bench init`, `bench tracks`).
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>

#include "core/io/colmap_model.hpp"

namespace prism3d::app {

// Camera-to-world pose of every image of the GT model (gt/sparse: the mid-exposure poses).
std::map<std::string, Eigen::Matrix4d> gt_mid_poses(const io::ColmapModel& gt);

// Each view's exposure-mean pose (eval::mean_pose of its sub-frames in SCENE/gt/subframes.txt),
// camera-to-world; empty when the file is absent.
std::map<std::string, Eigen::Matrix4d> gt_exposure_mean_poses(const std::filesystem::path& scene);

}  // namespace prism3d::app
