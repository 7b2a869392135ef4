#include "core/train/background.hpp"

namespace prism3d::train {

Eigen::Vector3f training_background(BackgroundMode mode, Rng& rng) {
  switch (mode) {
    case BackgroundMode::kRandom: {
      const float r = static_cast<float>(rng.uniform());
      const float g = static_cast<float>(rng.uniform());
      const float b = static_cast<float>(rng.uniform());
      return {r, g, b};
    }
    case BackgroundMode::kWhite: return Eigen::Vector3f::Ones();
    case BackgroundMode::kBlack: break;
  }
  return Eigen::Vector3f::Zero();
}

}  // namespace prism3d::train
