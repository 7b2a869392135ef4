#pragma once
// sRGB <-> linear conversions and the linear-light averaging that forms synthetic motion blur.
#include <vector>

#include "core/io/image.hpp"

namespace prism3d::synth {

float srgb_to_linear(float c);
float linear_to_srgb(float c);
io::Image to_linear(const io::Image& srgb);
io::Image to_srgb(const io::Image& linear);
// Mean of equally sized linear images (throws prism3d::Error on a size mismatch or empty list).
io::Image mean_image(const std::vector<const io::Image*>& images);
// Box-filter downsampling by an integer factor (used on linear images for supersampling).
io::Image downsample_box(const io::Image& image, int factor);

}  // namespace prism3d::synth
