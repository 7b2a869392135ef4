#include "core/train/lr_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace prism3d::train {

double ExponentialLr::at(int step) const {
  if (total_steps <= 0) return lr0;
  return lr0 * std::pow(final_factor, double(step) / double(total_steps));
}

double LogLinearLr::at(int step) const {
  if (step < 0 || (lr_init == 0.0 && lr_final == 0.0)) return 0.0;
  double delay = 1.0;
  if (delay_steps > 0) {
    const double f = std::clamp(double(step) / delay_steps, 0.0, 1.0);
    delay = delay_mult + (1.0 - delay_mult) * std::sin(0.5 * std::numbers::pi * f);
  }
  const double tau = max_steps > 0 ? std::clamp(double(step) / max_steps, 0.0, 1.0) : 1.0;
  return delay * std::exp((1.0 - tau) * std::log(lr_init) + tau * std::log(lr_final));
}

}  // namespace prism3d::train
