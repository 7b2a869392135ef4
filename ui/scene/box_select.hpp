#pragma once
// Rectangle selection in the viewport: which Gaussians' centres project into a screen box.
#include <cstdint>
#include <vector>

#include "core/render/camera.hpp"
#include "core/render/gaussians.hpp"

namespace prism3d::ui {

struct PixelRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // any two opposite corners, pixels of cam's image
};

// 1 for each Gaussian whose mean is in front of the near plane and projects (pinhole, pixel
// centres at +0.5 as the rasterizer) inside the rectangle; `selectable` (empty = all) masks out
// Gaussians the user cannot see (outside the crop box). With `add`, `current` stays selected.
std::vector<std::uint8_t> select_in_rect(const render::Gaussians& g, const render::Camera& cam, PixelRect rect,
                                         const std::vector<std::uint8_t>& selectable,
                                         const std::vector<std::uint8_t>& current, bool add, float near_plane = 0.01f);

// A selection `mask` made on the Gaussians `made_on`, as a mask over `now` (a later snapshot that
// training may have relocated, densified or pruned): the same Gaussians, found by id; those that
// no longer exist drop out. Empty when the mask does not fit made_on (or made_on is null).
std::vector<std::uint8_t> carry_selection(const std::vector<std::uint8_t>& mask, const render::Gaussians* made_on,
                                          const render::Gaussians& now);

}  // namespace prism3d::ui
