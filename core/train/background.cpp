#include "core/train/background.hpp"

#include <string>

#include "core/common/error.hpp"

namespace prism3d::train {

BackgroundMode parse_background_mode(std::string_view text) {
  if (text == "random") return BackgroundMode::kRandom;
  if (text == "black") return BackgroundMode::kBlack;
  if (text == "white") return BackgroundMode::kWhite;
  throw Error("option --bg: expected random, black or white, got '" + std::string(text) + "'");
}

Eigen::Vector3f training_background(BackgroundMode mode, Rng& rng) {
  switch (mode) {
    case BackgroundMode::kRandom: {
      const float r = static_cast<float>(rng.uniform());
      const float g = static_cast<float>(rng.uniform());
      const float b = static_cast<float>(rng.uniform());
      return {r, g, b};
    }
    case BackgroundMode::kWhite:
      return Eigen::Vector3f::Ones();
    case BackgroundMode::kBlack:
      break;
  }
  return Eigen::Vector3f::Zero();
}

}  // namespace prism3d::train
