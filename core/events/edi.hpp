#pragma once
// Event-based double integral (EDI, docs/method.md#edi): pseudo-sharp images at mid-exposure
// from a blurry image and the events of its exposure, per image and for a whole scene folder.
//
// Model, per pixel, reference t_ref = (t_start + t_end) / 2, T = t_end - t_start:
//   B = L(t_ref) * D(c),  D(c) = (1/T) * integral over the exposure of exp(c * E(t)) dt,
// E(t) = signed event count between t_ref and t (negative direction before t_ref).
// Colour space: EDI holds in linear light (the blur is an average of linear intensities and the
// events fire on log linear luminance), so sRGB images are decoded, divided by D, re-encoded.
// The sensor is monochrome: the same factor 1/D scales R, G and B.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/events/binning.hpp"
#include "core/common/enum_names.hpp"
#include "core/events/contrast_search.hpp"
#include "core/events/warp_consistency.hpp"
#include "core/io/events.hpp"
#include "core/io/colour.hpp"
#include "core/io/image.hpp"

namespace prism3d::events {

enum class EdiMethod {
  kExact,   // E piecewise constant between each pixel's raw events, integrated exactly
  kBinned,  // E sampled at the bin boundaries (E2NeRF style, docs/method.md#edi)
};
PRISM3D_ENUM_NAMES(EdiMethod, {EdiMethod::kExact, "exact"}, {EdiMethod::kBinned, "binned"})

struct EdiOptions {
  EdiMethod method = EdiMethod::kExact;
  int bins = 13;            // kBinned only
  std::optional<double> c;  // fixed contrast threshold; empty: estimated per image (see contrast_search.hpp)
  double c_min = 0.05;      // search interval of the estimate (searched in log c; real sensors
  double c_max = 1.0;       // are set anywhere from about 0.1 to 0.5)
  // Scenes only, with c empty: estimate per image, then deblur every image with the median of the
  // estimates (one sensor has one threshold; the per-image estimates scatter with the content).
  bool share_c = false;
  int search_evaluations = 15;                            // golden-section evaluations of the energy
  ContrastEnergyKind energy = ContrastEnergyKind::kWarp;  // see contrast_search.hpp, warp_consistency.hpp
  double tv_weight = 0.15;              // kEdgeAgreement: phi = w * sum|grad L| - sum edges(L) * edges(M)
  double event_decay_s = 1.0;           // kEdgeAgreement: temporal decay of the event image M
  double event_decay_fraction = 0.125;  // kEventCorrelation: decay of M+ as a fraction of T
  double near_fraction = 1.0 / 6;       // kFarGradient: "near t_ref" is within this fraction of T
  int far_min_events = 1;               // kFarGradient: pixels with fewer events are left out
  bool log_energy = false;              // the energy sees log(1e-3 + L) instead of L
  double smooth_px = 0;                 // kFarGradient: Gaussian sigma (px) of the latent before its gradient
  WarpConsistencyOptions warp;          // kWarp: tiles, shift range, smoothing
  // The sensor's log offset: events count changes of log(eps + Y), so (Y + eps) is what scales by
  // exp(c E): L = (B + eps) / D - eps. 0: the plain L = B / D.
  double log_eps = 0;
  bool srgb = true;          // inputs/outputs are sRGB-encoded (EDI itself runs in linear light)
  double saturation = 0.99;  // encoded grey >= this: pixel kept as is, ignored by the energy
  // Called after each image of a scene (done counts from 1).
  std::function<void(int done, int total, const std::string& name)> progress;
};

// Per-pixel denominators D(c). Exact: from one pixel's time-sorted events inside [t_start, t_end].
// t_ref: the reference time (NaN: mid-exposure).
double edi_pixel_denominator_exact(const double* t, const std::int8_t* p, std::size_t n, double t_start, double t_end,
                                   double c, double t_ref = std::numeric_limits<double>::quiet_NaN());
// Binned: E at the bins+1 boundaries b_k (E(b_k) = sum_{i<k} e_i relative to the value at the
// centre; odd bin counts use the mean of the two boundaries around it) and
// D = mean_k exp(c * E(b_k)). `stride` is the distance between consecutive bins in `counts`.
double edi_pixel_denominator_binned(const std::int32_t* counts, int bins, std::size_t stride, double c);

// Whole-image versions, [y][x]; all ones for a zero-length exposure.
std::vector<double> edi_denominators_exact(const PixelEvents& events, double c,
                                           double t_ref = std::numeric_limits<double>::quiet_NaN());
std::vector<double> edi_denominators_binned(const EventBins& bins, double c);

// Linear-light EDI with given denominators: the grey value becomes (Y + eps) / D - eps and R, G, B
// are scaled by the same factor, clamped to [0, 1]; pixels whose grey value is saturated
// (>= saturation_linear) are kept as they are.
io::Image apply_denominators(const io::Image& blurry_linear, const std::vector<double>& denominators,
                             double saturation_linear, double log_eps = 0);
// The grey latent value of one pixel: (y + eps) / d - eps, clamped to [0, 1].
inline double edi_latent(double y, double d, double log_eps) {
  const double v = (y + log_eps) / d - log_eps;
  return v < 0 ? 0 : (v > 1 ? 1 : v);
}

// sRGB transfer function (IEC 61966-2-1), per component, and for whole images (core/io/colour).
using io::linear_to_srgb;
using io::srgb_to_linear;
inline io::Image image_to_linear(const io::Image& srgb) { return io::to_linear(srgb); }
inline io::Image image_to_srgb(const io::Image& linear) { return io::to_srgb(linear); }
// Rec. 709 luminance of a linear RGB image, [y][x].
std::vector<float> luminance(const io::Image& linear);

struct EdiImageResult {
  io::Image image;    // same encoding as the input
  double c = 0;       // threshold used (estimated or fixed)
  double energy = 0;  // the search's energy at c (computed also for a fixed c)
  // The energy the estimate came from: options.energy, or kEventCorrelation when the far-gradient
  // search ended at the bottom of the range.
  ContrastEnergyKind energy_kind = ContrastEnergyKind::kWarp;
  std::size_t events = 0;  // events inside the exposure
};
// One blurry image (encoded as options.srgb says) with the scene's event stream and its exposure.
// A zero-length exposure returns the image itself. Throws prism3d::Error when events lie outside
// the image.
EdiImageResult deblur_image(const io::Image& blurry, const io::EventStream& events, const io::Exposure& exposure,
                            const EdiOptions& options);

struct EdiImage {
  std::string name;  // file name in images/
  io::Image image;   // pseudo-sharp, same encoding as images/
  double c = 0;
  double energy = 0;
  ContrastEnergyKind energy_kind = ContrastEnergyKind::kWarp;
  std::size_t events = 0;
  double exposure_s = 0;
};
struct EdiResult {
  std::vector<EdiImage> images;  // the order of images/ (file-name order)
};
// Every image of SCENE (docs/formats.md#scene-folder) deblurred with events/events.{h5,txt} and
// events/exposures.txt. Throws prism3d::Error when the scene has no events or exposures, an
// exposure names a missing image, an image has no exposure, or the sensor size differs from the
// images'.
EdiResult deblur_scene_with_events(const std::filesystem::path& scene, const EdiOptions& options);

}  // namespace prism3d::events
