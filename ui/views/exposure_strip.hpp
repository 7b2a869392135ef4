#pragma once
// The exposure scrubber (u in [0,1], play) and the strip of one image: blurry input, its EDI
// image (PRISM3D-E runs), re-blurred render (mean over the n virtual views), latent sharp at u,
// GT sharp, error heatmap. Renders come from the CPU rasterizer, on demand, cached in textures.
#include <cstdint>
#include <filesystem>
#include <optional>

#include "core/io/image.hpp"
#include "core/train/snapshot.hpp"
#include "ui/gl/texture.hpp"
#include "ui/studio_state.hpp"

namespace prism3d::ui {

struct StripImages {
  std::optional<io::Image> blurry, edi, reblurred, sharp, gt, error;
  double error_mean = 0;  // mean |re-blurred - blurry| when both exist
};

// Renders the images of trajectory `image` of snap at exposure time u, at most max_width wide;
// the blurry input and GT come from scene_dir, the EDI image from run_dir/edi/images/ (each
// absent when its folder or file is).
StripImages compute_strip(const train::Snapshot& snap, int image, float u, const std::filesystem::path& scene_dir,
                          int max_width, const std::filesystem::path& run_dir = {});

class ExposureStrip {
 public:
  void draw(const train::Snapshot& snap, StudioState& state, const std::filesystem::path& scene_dir,
            const std::filesystem::path& run_dir = {});

 private:
  static constexpr int kImages = 6;  // input, EDI, re-blurred, sharp at u, GT sharp, error
  gl::ImageTexture tex_[kImages];
  bool have_[kImages] = {};
  int cached_image_ = -2;
  float cached_u_ = -1;
  std::uint64_t cached_version_ = 0;
  double last_compute_time_ = -1e9;
  bool auto_refresh_ = true;
  double error_mean_ = 0;
};

}  // namespace prism3d::ui
