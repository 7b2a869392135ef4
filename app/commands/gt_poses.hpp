#pragma once
// Ground-truth camera poses of a synth scene folder, by image name, for the benchmarks that
// judge poses (`bench init`, `bench tracks`).
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/io/colmap_model.hpp"
#include "core/sfm/cross_blur.hpp"

namespace prism3d::app {

// Camera-to-world pose of every image of the GT model (gt/sparse: the mid-exposure poses).
std::map<std::string, Eigen::Matrix4d> gt_mid_poses(const io::ColmapModel& gt);

// Each view's exposure-mean pose (eval::mean_pose of its sub-frames in SCENE/gt/subframes.txt),
// camera-to-world; empty when the file is absent.
std::map<std::string, Eigen::Matrix4d> gt_exposure_mean_poses(const std::filesystem::path& scene);

// Each view's true blur path (full-resolution px, names' order) for `bench init --gt-blur-paths`:
// per sub-frame of SCENE/gt/subframes.txt, the median over the GT points of their projection's
// displacement from its exposure centroid. Throws when the scene has no sub-frames for a name.
std::vector<sfm::BlurPath> gt_blur_paths(const std::filesystem::path& scene, const io::ColmapModel& gt,
                                         const std::vector<std::string>& names);

}  // namespace prism3d::app
