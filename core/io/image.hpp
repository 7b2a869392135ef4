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

// Throws prism3d::Error naming the file when it is missing, unreadable or corrupt.
Image read_image(const std::filesystem::path& path);
// Width and height from the file header (PNG, JPEG; other formats are decoded) without decoding
// the pixels. Throws like read_image.
struct ImageSize {
  int width = 0;
  int height = 0;
};
ImageSize read_image_size(const std::filesystem::path& path);
// True for the extensions read_image handles (.png, .jpg, .jpeg; any case).
bool is_image_file(const std::filesystem::path& path);
// bits: 8 or 16 (PNG only for 16). Values are clamped to [0,1]. Written atomically.
void write_image(const std::filesystem::path& path, const Image& image, int bits = 8);

}  // namespace prism3d::io
