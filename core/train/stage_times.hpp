#pragma once
// Wall time of each stage of one training iteration: what `prism3d bench train` breaks a run
// down into (docs/benchmarks.md, "Training loop profile").
#include <chrono>

namespace prism3d::train {

struct StageTimes {
  double forward = 0;       // rasterizer forward of the n virtual views
  double blur_mean = 0;     // mean of the n renders
  double loss = 0;          // L1 + D-SSIM and their image gradient
  double regularisers = 0;  // MCMC opacity / scale terms
  double event_loss = 0;    // --event-loss term
  double backward = 0;      // rasterizer backward of the n views, gradients accumulated
  double trajectory = 0;    // virtual poses, pose gradients through the curve, curve Adam step
  double checks = 0;        // gradient buffer reset and the finite check
  double adam = 0;          // Gaussian Adam step
  double strategy = 0;      // MCMC relocation / addition / noise, or ADC
  double total = 0;         // the whole iteration

  StageTimes& operator+=(const StageTimes& o) {
    forward += o.forward, blur_mean += o.blur_mean, loss += o.loss, regularisers += o.regularisers;
    event_loss += o.event_loss, backward += o.backward, trajectory += o.trajectory, checks += o.checks;
    adam += o.adam, strategy += o.strategy, total += o.total;
    return *this;
  }
};

// Adds the time since the previous lap to a StageTimes field.
class StageClock {
 public:
  void lap(double& slot) {
    const auto now = std::chrono::steady_clock::now();
    slot += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace prism3d::train
