#pragma once
// A text file of per-view blur paths (e.g. from an estimator or an IMU), one line per image:
// `NAME dx1 dy1 dx2 dy2 ...`, full-resolution px at equally spaced instants of the exposure.
// '#' starts a comment line.
#include <filesystem>
#include <string>
#include <vector>

#include "core/sfm/cross_blur.hpp"

namespace prism3d::sfm {

// The paths of `names`, in that order, each recentred on its centroid. Throws prism3d::Error
// naming the file (and line) for an unreadable file, a malformed or duplicate line, or a name
// without a path.
std::vector<BlurPath> read_blur_paths(const std::filesystem::path& file, const std::vector<std::string>& names);

}  // namespace prism3d::sfm
