#pragma once
// The densification strategy a run's config asks for, with PRISM3D's schedule
// (docs/method.md#mcmc): the one place that turns TrainConfig into strategy options.
#include <cstddef>
#include <memory>

#include "core/train/strategy.hpp"
#include "core/train/train_config.hpp"

namespace prism3d::train {

// growth_ceiling: the most Gaussians any step may leave (cap_max and --max-gaussians).
std::unique_ptr<Strategy> make_strategy(const TrainConfig& config, std::size_t growth_ceiling);

}  // namespace prism3d::train
