#pragma once
// sRGB <-> linear conversions and the linear-light averaging that forms synthetic motion blur.
#include <vector>

#include "core/io/colour.hpp"
#include "core/io/image.hpp"

namespace prism3d::synth {

using io::linear_to_srgb;
using io::srgb_to_linear;
using io::to_linear;
using io::to_srgb;
// Mean of equally sized linear images (throws prism3d::Error on a size mismatch or empty list).
io::Image mean_image(const std::vector<const io::Image*>& images);
// Box-filter downsampling by an integer factor (used on linear images for supersampling).
io::Image downsample_box(const io::Image& image, int factor);

}  // namespace prism3d::synth
