#pragma once
// The warp-consistency energy of the contrast-threshold search (docs/method.md#contrast-threshold):
// with the right threshold C, the latent log image at an exposure end, l(t_k) = l(t_ref) + C E_k
// (E_k the signed event count from t_ref to t_k), is the latent at t_ref moved by the camera's
// motion. Per tile the best shift u_k is searched, and the energy is the part of the event-predicted
// change C E_k that no shift explains:
//   phi(c) = sum_tiles min_u sum_x (l_c(x) + c E_k(x) - l_c(x + u))^2 / sum_tiles sum_x (c E_k(x))^2,
// summed over both ends (the shift search: every shift on a quarter of the tile's pixels, the full
// tile around the best, then a parabolic sub-pixel step). Per-pixel quantization errors of the events scale with c in
// the numerator and the denominator alike, so unlike sharpness energies it is not pulled towards small c by them.
#include <cstdint>
#include <vector>

#include "core/events/binning.hpp"

namespace prism3d::events {

struct WarpConsistencyOptions {
  int tile = 16;       // tile side (px); each tile has its own shift
  int max_shift = 16;  // shifts searched in [-r, r]^2, r = min(max_shift, shift_fraction * max(w, h))
  double shift_fraction = 0.1;
  double smooth_px = 2.0;    // Gaussian sigma (px) of the log latents before they are compared
  double log_offset = 1e-3;  // l = log(log_offset + L)
};

class WarpConsistency {
 public:
  // mask: pixels that take part (empty: all); events: those of the exposure.
  WarpConsistency(const PixelEvents& events, double t_ref, std::vector<std::uint8_t> mask,
                  const WarpConsistencyOptions& options = {});
  // latent: the grey linear latent at t_ref for threshold c, [y][x].
  double evaluate(const std::vector<float>& latent, double c) const;
  int radius() const { return radius_; }

 private:
  int width_, height_, radius_;
  WarpConsistencyOptions options_;
  std::vector<std::uint8_t> mask_;
  std::vector<float> e_start_, e_end_;  // signed counts from t_ref to each end
};

}  // namespace prism3d::events
