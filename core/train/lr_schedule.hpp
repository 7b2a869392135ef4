#pragma once
// Learning-rate schedules (docs/method.md#optimiser). Both are pure functions of the step, so the trainer can
// set each group's lr at every iteration (and after a resume) without scheduler state.
namespace prism3d::train {

// gsplat / torch ExponentialLR with gamma = final_factor^(1/total_steps):
// lr(t) = lr0 * final_factor^(t / total_steps). Not clamped: like torch, it keeps decaying
// past total_steps.
struct ExponentialLr {
  double lr0 = 1e-3;
  double final_factor = 0.01;
  int total_steps = 7000;
  double at(int step) const;
};

// Inria 3DGS get_expon_lr_func: log-linear interpolation from lr_init to lr_final over
// max_steps (tau clamped to [0, 1]), optionally with the delayed warm-up
// lr_delay_mult + (1 - lr_delay_mult) sin(pi/2 clip(t / delay_steps)) (inert when delay_steps=0).
struct LogLinearLr {
  double lr_init = 1.6e-4;
  double lr_final = 1.6e-6;
  int max_steps = 30000;
  int delay_steps = 0;
  double delay_mult = 1.0;
  double at(int step) const;
};

}  // namespace prism3d::train
