#pragma once
// Ground-truth surface points for gt/sparse: unprojected from the depth maps of the sharp
// mid-exposure views, kept when at least two views see them (depth test), with the tracks and
// colours observed in those views.
#include <cstdint>
#include <vector>

#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"
#include "core/synth/pose.hpp"

namespace prism3d::synth {

struct ViewObservation {
  Eigen::Isometry3d c2w;
  const io::Image* srgb;            // sharp image (sRGB)
  const std::vector<float>* depth;  // camera z per pixel
};

// Fills model.points and the xys / point3d_ids of model.images (ids 1..N in view order).
void add_surface_points(io::ColmapModel& model, const Intrinsics& K, const std::vector<ViewObservation>& views,
                        int count, std::uint64_t seed);

}  // namespace prism3d::synth
