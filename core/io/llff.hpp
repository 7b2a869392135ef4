#pragma once
// The LLFF layout of Deblur-NeRF / ExBluRF / E2NeRF (docs/formats.md#llff): poses_bounds.npy
// (c2w in LLFF axes + hwf + near/far) and optional hwf_cxcy.npy, converted to a COLMAP-equivalent
// model in OpenCV axes (world-to-camera, PINHOLE).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/io/colmap_model.hpp"

namespace prism3d::io {

struct LlffPoses {
  ColmapModel model;                              // one PINHOLE camera (id 1), images 1..N, no points
  std::vector<std::pair<double, double>> bounds;  // near, far per image
};

// image_names: the files of images/ in name order (their count must match the poses);
// width/height: the size of those images (intrinsics are rescaled from the stored hwf).
LlffPoses read_llff_poses(const std::filesystem::path& scene_dir, const std::vector<std::string>& image_names,
                          int width, int height);

// Inverse direction (for tests and export): writes poses_bounds.npy from a model whose images
// follow image_names, with focal fx of camera 1 and the given bounds.
void write_llff_poses(const std::filesystem::path& scene_dir, const ColmapModel& model,
                      const std::vector<std::string>& image_names,
                      const std::vector<std::pair<double, double>>& bounds);

}  // namespace prism3d::io
