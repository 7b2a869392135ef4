#include "core/train/strategy_factory.hpp"

#include <algorithm>
#include <string>

#include "core/common/error.hpp"
#include "core/train/adc.hpp"
#include "core/train/mcmc.hpp"

namespace prism3d::train {

std::unique_ptr<Strategy> make_strategy(const TrainConfig& config, std::size_t growth_ceiling) {
  switch (config.densify) {
    case Densify::kMcmc: {
      McmcOptions o;
      o.cap_max = growth_ceiling;
      // PRISM3D's window: refine in (500, T-1000), noise until T-500 for the 7k default; shorter
      // runs keep the same proportions so they still grow.
      const int T = config.iterations;
      o.refine_start = std::min(500, T / 14);
      o.refine_stop = T >= 7000 ? T - 1000 : static_cast<int>(T * 6 / 7);
      o.noise_stop_before_end = std::min(500, T / 14);
      return std::make_unique<McmcStrategy>(o);
    }
    case Densify::kAdc: {
      AdcOptions o;
      o.max_gaussians = config.max_gaussians > 0 ? std::size_t(config.max_gaussians) : 0;
      return std::make_unique<AdcStrategy>(o);
    }
  }
  throw Error(std::string("--densify: unknown strategy '") + to_string(config.densify) + "'");
}

}  // namespace prism3d::train
