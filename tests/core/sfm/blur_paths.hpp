#pragma once
// Curved blur paths of 11 instants, as a shaken camera's exposure draws them, for the tests of
// blur-equalised flow and of blur path estimation.
#include <cmath>

#include "core/sfm/cross_blur.hpp"

namespace prism3d::sfm::test {

// length px along angle_deg, bent across by bend px (both ends move the same way); recentred.
inline BlurPath curved(double length, double angle_deg, double bend) {
  BlurPath p;
  const double a = angle_deg * M_PI / 180, c = std::cos(a), s = std::sin(a);
  for (int j = 0; j < 11; ++j) {
    const double u = j / 10.0 - 0.5, along = length * u, across = bend * (u * u - 1.0 / 12);
    p.emplace_back(static_cast<float>(c * along - s * across), static_cast<float>(s * along + c * across));
  }
  return centred(p);
}

}  // namespace prism3d::sfm::test
