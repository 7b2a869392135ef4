#include "core/synth/shake.hpp"

#include <cmath>

#include "core/synth/rng.hpp"

namespace prism3d::synth {
namespace {

Vector6d random_direction(Rng& rng, double trans, double rot) {
  Vector6d d;
  for (int i = 0; i < 6; ++i) d[i] = rng.normal();
  d.head<3>() = d.head<3>().normalized() * trans;
  d.tail<3>() = d.tail<3>().normalized() * rot;
  return d;
}

}  // namespace

ShakeCurve random_shake(std::uint64_t seed, double trans, double rot_deg) {
  Rng rng(seed);
  const double rot = rot_deg * M_PI / 180.0;
  ShakeCurve c;
  // Over s in [-1/2, 1/2]: the linear term spans `speed` × extent, the quadratic one bends the
  // path (both ends move the same way), the cubic one changes the speed along it.
  const double speed = rng.uniform(0.6, 1.4);
  const double bend = rng.uniform(0.4, 1.2);
  const double jerk = rng.uniform(0.0, 0.8);
  c.c1 = speed * random_direction(rng, trans, rot);
  c.c2 = 2.0 * bend * random_direction(rng, trans, rot);
  c.c3 = 4.0 * jerk * random_direction(rng, trans, rot);
  return c;
}

}  // namespace prism3d::synth
