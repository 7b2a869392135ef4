#pragma once
// Background colour used when compositing renders during training (docs/method.md#background: one random colour
// per iteration, shared by all virtual views of that iteration; black at evaluation).
#include <Eigen/Core>
#include <string_view>

#include "core/train/rng.hpp"

namespace prism3d::train {

enum class BackgroundMode { kRandom, kBlack, kWhite };

// Parses "random" | "black" | "white" (the --bg option); throws prism3d::Error otherwise.
BackgroundMode parse_background_mode(std::string_view text);

// The colour for one training iteration. Only kRandom draws from `rng` (three uniforms in [0,1)).
Eigen::Vector3f training_background(BackgroundMode mode, Rng& rng);

}  // namespace prism3d::train
