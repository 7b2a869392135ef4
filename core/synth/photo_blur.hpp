#pragma once
// Real-texture blur scenes from a folder of real photos: each photo convolved in linear light
// along its own curved camera-shake path (a quadratic Bézier through the kernel centre at
// mid-exposure), written as a scene folder whose gt/sharp/ holds the originals
// (docs/formats.md#real-photo-blur-scenes). Camera shake that rotates the camera moves every
// pixel by about the same amount, so one kernel per photo is the model here; parallax within the
// exposure is not.
#include <filesystem>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "core/io/image.hpp"

namespace prism3d::synth {

// The kernel's path in pixels relative to the kernel centre: B(u) = (1-u)² p0 + 2u(1-u) p1 + u² p2,
// with B(½) = 0 (the mid-exposure position is the sharp photo's).
struct KernelPath {
  cv::Point2d p0, p1, p2;
  cv::Point2d at(double u) const;
};

// A path `length` px from end to end in a random direction, its middle pushed sideways by a
// random fraction in [-bend, bend] of the length.
KernelPath random_kernel_path(std::mt19937& rng, double length, double bend);

// The path's kernel: 4000 points along it splatted bilinearly, normalised to sum 1, square and
// odd-sized with the path's origin at the centre pixel. CV_32F.
cv::Mat rasterize_kernel(const KernelPath& path);

// The sRGB image blurred by `kernel` in linear light (edges reflected), back in sRGB.
io::Image blur_in_linear_light(const io::Image& srgb, const cv::Mat& kernel);

struct PhotoBlurOptions {
  double length_px = 30;  // end-to-end length of each path, in the photos' own pixels
  double bend = 0.4;      // sideways push of the path's middle, up to this fraction of its length
  unsigned seed = 1;      // the paths' random draw (photos in name order)
  int jpeg_quality = 95;  // of the blurred JPEGs
  bool quiet = false;
};

struct PhotoBlurResult {
  int photos = 0;
  std::vector<std::string> lines;  // one per photo, as written to gt/blur_kernels.txt
};

// Blurs every PNG/JPEG of `photos` (one at a time) into out/images/ (JPEGs keep the original's
// EXIF, so its focal length and camera model reach the initializer; the pixels stay in their stored
// orientation, which the copied Orientation tag describes), copies the originals to out/gt/sharp/
// and writes out/gt/blur_kernels.txt. Throws prism3d::Error naming the file that is wrong.
PhotoBlurResult blur_photo_folder(const std::filesystem::path& photos, const std::filesystem::path& out,
                                  const PhotoBlurOptions& options);

}  // namespace prism3d::synth
