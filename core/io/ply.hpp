#pragma once
// 3DGS PLY (docs/formats.md#gaussian-ply): reads binary little-endian and ASCII, with or without normals,
// SH degree 0..3 from the number of f_rest properties; writes binary LE with the 62 standard floats.
#include <filesystem>

#include "core/render/gaussians.hpp"

namespace prism3d::io {

struct PlyGaussians {
  render::Gaussians gaussians;
  int sh_degree = 0;  // degree present in the file (missing coefficients are zero)
};

PlyGaussians read_gaussian_ply(const std::filesystem::path& path);
// Written atomically.
void write_gaussian_ply(const std::filesystem::path& path, const render::Gaussians& g);

}  // namespace prism3d::io
