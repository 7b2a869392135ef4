#pragma once
// Background colour used when compositing renders during training (docs/method.md#background: one random colour
// per iteration, shared by all virtual views of that iteration; black at evaluation).
#include <Eigen/Core>
#include "core/common/enum_names.hpp"
#include "core/train/rng.hpp"

namespace prism3d::train {

enum class BackgroundMode { kRandom, kBlack, kWhite };
PRISM3D_ENUM_NAMES(BackgroundMode, {BackgroundMode::kRandom, "random"}, {BackgroundMode::kBlack, "black"},
                   {BackgroundMode::kWhite, "white"})

// The colour for one training iteration. Only kRandom draws from `rng` (three uniforms in [0,1)).
Eigen::Vector3f training_background(BackgroundMode mode, Rng& rng);

}  // namespace prism3d::train
