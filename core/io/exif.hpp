#pragma once
// The EXIF tags of a JPEG that the pipeline uses: the orientation the image is shown in, and the
// focal length (35 mm equivalent, or in mm with the sensor's pixel pitch). Reading never throws:
// malformed, truncated or missing EXIF gives the fields it could read, the others empty.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace prism3d::io {

struct ExifInfo {
  bool found = false;   // the file has an EXIF APP1 segment with a valid TIFF header
  int orientation = 1;  // 0x0112: 1 as stored, 2 mirrored, 3 rotated 180, 4 flipped, 5-8 with rows and columns swapped
  std::optional<double> focal_35mm;         // 0xA405 FocalLengthIn35mmFilm, mm (> 0)
  std::optional<double> focal_mm;           // 0x920A FocalLength, mm (> 0)
  std::optional<double> focal_plane_x_res;  // 0xA20E FocalPlaneXResolution, pixels per unit (> 0)
  int focal_plane_unit = 2;                 // 0xA210 FocalPlaneResolutionUnit: 2 inch, 3 cm, 4 mm, 5 um
  std::optional<int> pixel_x_dimension;     // 0xA002 PixelXDimension: the stored width the tags refer to
  std::optional<int> pixel_y_dimension;     // 0xA003 PixelYDimension
  std::string make, model;                  // 0x010F, 0x0110 (trailing NULs and spaces removed)
};

// EXIF of a JPEG file's bytes: the APP1 "Exif" segment before the first start of scan. Bytes that
// are not a JPEG give a default ExifInfo (found = false). Safe on any input.
ExifInfo read_exif(const unsigned char* data, std::size_t size);

// The same from a file's leading bytes (EXIF sits in the first 64 KiB). A default ExifInfo for
// files without EXIF (PNG included) or that cannot be read.
ExifInfo read_exif_file(const std::filesystem::path& path);

// The size of the focal plane unit in mm (inch 25.4, cm 10, mm 1, um 0.001); nullopt for others.
std::optional<double> focal_plane_unit_mm(int unit);

// True for orientations 5-8, whose displayed image has the stored height as its width.
inline bool orientation_swaps_axes(int orientation) { return orientation >= 5 && orientation <= 8; }

}  // namespace prism3d::io
