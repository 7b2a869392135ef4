#pragma once
// The builtin SfM's state as a COLMAP model at full resolution (registered images, coloured
// points with their tracks), and the statistics every initialiser reports of its model.
#include <string>
#include <vector>

#include "core/io/colmap_model.hpp"
#include "core/math/camera_models.hpp"
#include "core/sfm/initialize.hpp"
#include "core/sfm/sfm_state.hpp"
#include "core/sfm/working_images.hpp"

namespace prism3d::sfm {

// Image ids are 1 + the index in `names`; pixels scale from working to full resolution.
io::ColmapModel to_colmap(const SfmState& state, const WorkingImages& work, const std::vector<std::string>& names,
                          int full_w, int full_h, math::CameraModel model);

// Registered images, points, mean reprojection error and focal of r.model into r.stats.
void fill_model_stats(InitResult& r);

}  // namespace prism3d::sfm
