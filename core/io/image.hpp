#pragma once
// Images in memory: float RGB in [0,1], row-major HWC. Files: 8/16-bit PNG, JPEG (OpenCV).
#include <filesystem>
#include <vector>

namespace prism3d::io {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<float> data;  // [H][W][3]

  float* pixel(int x, int y) { return data.data() + (static_cast<size_t>(y) * width + x) * 3; }
  const float* pixel(int x, int y) const { return data.data() + (static_cast<size_t>(y) * width + x) * 3; }
};

// Throws prism3d::Error naming the file when it is missing, unreadable or corrupt (a JPEG
// without its end-of-image marker counts as truncated). A JPEG's EXIF Orientation is applied:
// the image is as a viewer shows it (core/io/exif.hpp).
Image read_image(const std::filesystem::path& path);
// The same, decoded at 1/factor of the size (factor 1, 2, 4 or 8; each side must be a multiple
// of it): JPEGs are scaled while they are decoded (libjpeg's DCT scaling, so the full-size
// pixels are never in memory), other files are decoded and area-averaged. 8-bit precision.
Image read_image_reduced(const std::filesystem::path& path, int factor);
// Width and height from the file header (PNG, JPEG; other formats are decoded) without decoding
// the pixels, as read_image returns them (EXIF Orientation 5-8 swaps them). Throws like read_image.
struct ImageSize {
  int width = 0;
  int height = 0;
};
ImageSize read_image_size(const std::filesystem::path& path);
// The largest of 8, 4, 2, 1 that divides both sides and keeps the longest side at least min_side.
int reduction_factor(ImageSize size, int min_side);
// True for the extensions read_image handles (.png, .jpg, .jpeg; any case).
bool is_image_file(const std::filesystem::path& path);
// bits: 8 or 16 (PNG only for 16). Values are clamped to [0,1]. Written atomically.
void write_image(const std::filesystem::path& path, const Image& image, int bits = 8);

}  // namespace prism3d::io
