#pragma once
// Contrast-threshold estimation for EDI (docs/method.md#contrast-threshold): energies of the latent
// image L_c that are low at the true threshold, and a golden-section search of the minimum over an
// interval of c. The default, kWarp (core/events/warp_consistency.hpp), asks that the latents at
// the exposure's ends be shifts of the latent at t_ref; the others judge the latent at t_ref alone:
//   kFarGradient: phi = sum_x w(x) |grad L_c(x)| / sum_x w(x)
//     over the pixels that have no event within near_s of t_ref, w(x) = their event count. At t_ref
//     such a pixel lies between edges (every edge crossed it at another time), so the true latent
//     is flat there: residual blur (c too small: ramps of the jump's sign) and overshoot (c too
//     large: ramps of the other sign) both raise phi. On textured scenes the per-pixel quantisation
//     of the events adds gradients that grow with c, and its minimum falls below the truth.
//   kEventCorrelation (kFarGradient's fallback: deblur_image searches it when that minimum lies at
//     the bottom of the range): phi = -NCC(|grad L_c|, M+), M+ the unsigned event density with a
//     short decay (a fraction of the exposure). Events near t_ref fire exactly where the edges are
//     at t_ref, so the correlation peaks when L_c is neither under- nor over-compensated; it is
//     scale-free, so the monotone growth of |grad L_c| with c does not bias it.
//   kEdgeAgreement (EDI's original energy): phi = w * mean|grad L_c| - mean edges(L_c) * edges(M),
//     M the signed events with exp(-|t - t_ref| / decay) weights.
//   kSparsity: ||grad L_c||_1 / ||grad L_c||_2 (Krishnan et al.'s normalised sparsity) over the
//     pixels with events and their neighbours.
//   kEndsFlatness: the kFarGradient energy of the latent images at the exposure's start and end
//     (there every swept pixel lies on one side of its edge, the mid-exposure crossings included).
//   Why kWarp is the default, and how far each is from the truth on synthesised sensors:
//   docs/benchmarks.md#contrast-threshold-estimate.
#include <cstdint>
#include <functional>
#include <vector>

#include "core/common/enum_names.hpp"
#include "core/events/binning.hpp"

namespace prism3d::events {

// Sobel gradient magnitude, replicated border, [y][x]. The kernel is divided by 8 so that a unit
// step gives magnitude 1 (keeps the weight w independent of the kernel scaling).
std::vector<float> sobel_magnitude(const std::vector<float>& image, int width, int height);

// Separable Gaussian blur (sigma in pixels, radius ceil(3 sigma), replicated border), [y][x];
// sigma <= 0 returns the image unchanged.
std::vector<float> gaussian_blur(const std::vector<float>& image, int width, int height, double sigma);

// Binary edges: the magnitude min-max normalised over the valid pixels (mask != 0, or all when
// mask is empty), thresholded at mean + (1 - mean) / 3. Invalid pixels are never edges.
std::vector<std::uint8_t> edge_map(const std::vector<float>& magnitude, const std::vector<std::uint8_t>& mask);

// Event image M: per pixel sum of p * exp(-|t - t_ref| / decay_s) over the gathered events
// (p = 1 for every event when `unsigned_events`).
std::vector<float> event_image(const PixelEvents& events, double t_ref, double decay_s, bool unsigned_events = false);

// Normalised cross-correlation of a and b over the pixels with mask != 0 (0 when one is flat).
double normalised_cross_correlation(const std::vector<float>& a, const std::vector<float>& b,
                                    const std::vector<std::uint8_t>& mask);

// Far-event weights of kFarGradient: per pixel the number of events with |t - t_ref| > near_s,
// 0 for a pixel with any event within near_s of t_ref.
// Pixels with fewer than min_events events get 0.
std::vector<float> far_event_weights(const PixelEvents& events, double t_ref, double near_s, int min_events = 1);

enum class ContrastEnergyKind { kEventCorrelation, kEdgeAgreement, kFarGradient, kSparsity, kEndsFlatness, kWarp };
PRISM3D_ENUM_NAMES(ContrastEnergyKind, {ContrastEnergyKind::kWarp, "warp"}, {ContrastEnergyKind::kFarGradient, "far"},
                   {ContrastEnergyKind::kEventCorrelation, "ncc"}, {ContrastEnergyKind::kEdgeAgreement, "edges"},
                   {ContrastEnergyKind::kSparsity, "sparsity"}, {ContrastEnergyKind::kEndsFlatness, "ends"})

struct ContrastEnergyTerms {
  double tv = 0;         // mean |grad L| over valid pixels
  double agreement = 0;  // kEdgeAgreement: fraction of valid pixels that are edges in L and M;
                         // kEventCorrelation: NCC(|grad L|, M+)
  double energy = 0;     // kEdgeAgreement: tv_weight * tv - agreement; kEventCorrelation:
                         // -agreement; kFarGradient: weighted mean |grad L| on far-event pixels
};

// The energy of one latent grey image against fixed event edges. Sums are divided by the number
// of valid pixels (the argmin is unchanged; values become comparable across image sizes).
// Valid pixels: mask != 0 and not on the 1-pixel border (Sobel there sees the replicated edge).
class ContrastEnergy {
 public:
  // event_img: the signed M for kEdgeAgreement, the unsigned M+ for kEventCorrelation, the
  // far_event_weights for kFarGradient.
  // smooth_sigma (kFarGradient): the latent is blurred by this Gaussian before its gradient is taken.
  ContrastEnergy(int width, int height, std::vector<float> event_img, std::vector<std::uint8_t> mask, double tv_weight,
                 ContrastEnergyKind kind = ContrastEnergyKind::kEdgeAgreement, double smooth_sigma = 0);
  ContrastEnergyTerms evaluate(const std::vector<float>& latent_grey) const;
  const std::vector<std::uint8_t>& event_edges() const { return event_edges_; }

 private:
  int width_, height_;
  std::vector<std::uint8_t> mask_;
  std::vector<float> event_img_;
  std::vector<std::uint8_t> event_edges_;
  std::vector<std::uint8_t> region_;  // kSparsity: pixels with events, dilated by one
  double tv_weight_;
  ContrastEnergyKind kind_;
  double smooth_sigma_ = 0;
};

struct SearchResult {
  double x = 0;      // best evaluated point
  double value = 0;  // f(x)
  int evaluations = 0;
};
// Golden-section search for a minimum of f on [lo, hi] with `evaluations` calls of f (>= 2); the
// best point seen is returned (the energy is not convex, so the last bracket need not hold it).
SearchResult golden_section_minimise(const std::function<double(double)>& f, double lo, double hi, int evaluations);

}  // namespace prism3d::events
