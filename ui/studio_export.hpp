#pragma once
// What export writes: the scene with the (non-destructive) crop box applied.
#include "core/render/gaussians.hpp"
#include "ui/studio_state.hpp"

namespace prism3d::ui {

// The Gaussians whose means lie inside the box (all of them when the box is disabled).
render::Gaussians apply_crop(const render::Gaussians& g, const CropBox& box);

}  // namespace prism3d::ui
