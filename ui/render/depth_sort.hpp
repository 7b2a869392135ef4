#pragma once
// Back-to-front ordering of Gaussians for alpha blending, recomputed whenever the view changes.
// Small scenes use std::sort; large ones (>= kRadixThreshold) an LSD radix sort on the depth bits.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace prism3d::ui {

inline constexpr std::size_t kRadixThreshold = 1 << 16;

struct DepthSortInput {
  const float* means = nullptr;  // [N][3]
  std::size_t count = 0;
  Eigen::Vector3f view_row_z = Eigen::Vector3f::UnitZ();  // third row of R (world -> camera)
  float view_t_z = 0;
  float near_plane = 0.01f;
  const std::uint8_t* visible = nullptr;  // optional [N] mask: 0 = hidden (crop box, deleted)
};

// Indices of the Gaussians in front of the near plane, farthest first.
std::vector<std::uint32_t> sort_back_to_front(const DepthSortInput& in, bool force_radix = false);

}  // namespace prism3d::ui
