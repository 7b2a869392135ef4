#pragma once
// The focal length in pixels from a JPEG's EXIF FocalLengthIn35mmFilm tag, when present.
#include <filesystem>
#include <optional>

namespace prism3d::sfm {

// f_px = f_35mm / 36 mm * max(W, H). nullopt for non-JPEG files, no EXIF or no such tag; never
// throws on malformed data.
std::optional<double> focal_from_exif(const std::filesystem::path& image, int width, int height);

// The same from JPEG bytes already in memory.
std::optional<double> focal_from_exif_bytes(const unsigned char* data, size_t size, int width, int height);

}  // namespace prism3d::sfm
