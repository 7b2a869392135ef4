#pragma once
// Pictures from the current GL context without a window: a Gaussian scene from one camera
// (`prism3d screenshot --panel viewport`, the golden tests) and pixel read-back helpers.
#include <vector>

#include "core/io/image.hpp"
#include "core/render/camera.hpp"
#include "core/render/gaussians.hpp"
#include "ui/render/splat_renderer.hpp"

namespace prism3d::ui {

// Renders g from cam. float_output reads the RGBA32F accumulation target (colour mode only,
// no 8-bit rounding) instead of the displayed RGBA8 image.
io::Image render_gaussians(const render::Gaussians& g, const render::Camera& cam, const SplatStyle& style,
                           bool float_output = false);

// Top-row-first RGBA8 / RGBA float pixels -> float RGB image.
io::Image image_from_rgba8(const std::vector<unsigned char>& rgba, int width, int height);
io::Image image_from_rgba_float(const std::vector<float>& rgba, int width, int height);

}  // namespace prism3d::ui
