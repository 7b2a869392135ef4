#pragma once
// The focal-length prior of the builtin SfM from a photo's EXIF (core/io/exif.hpp reads the tags).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

#include "core/io/exif.hpp"

namespace prism3d::sfm {

struct FocalPrior {
  double px = 0;       // focal length in pixels of the image as displayed, at width x height
  std::string source;  // which tags gave it, for the log ("FocalLength 6.3 mm, FocalPlaneXResolution ...")
};

// width x height: the image as displayed (after its Orientation). In order:
//   FocalLength (mm) x FocalPlaneXResolution (px per unit) / unit (mm), scaled by the stored width
//     over PixelXDimension when that tag exists (the file was resized after the camera wrote it);
//   FocalLengthIn35mmFilm x the image diagonal / 43.27 mm (the diagonal of 36 x 24 mm film).
// The stored width is the displayed height for orientations 5-8. nullopt when neither exists.
std::optional<FocalPrior> focal_prior(const io::ExifInfo& exif, int width, int height);

// The same from a file's leading bytes (EXIF sits in the first 64 KiB). nullopt for files
// without EXIF (PNG included) or that cannot be read.
std::optional<FocalPrior> focal_prior_from_file(const std::filesystem::path& image, int width, int height);

}  // namespace prism3d::sfm
