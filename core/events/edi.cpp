// EDI deblurring: per-pixel denominators (exact and binned), colour handling, contrast search and
// the scene-level driver used by `prism3d edi` and the initializer.
#include "core/events/edi.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "core/common/error.hpp"
#include "core/events/contrast_search.hpp"
#include "core/events/warp_consistency.hpp"
#include "core/io/scene.hpp"

namespace prism3d::events {

namespace {

// exp of a clamped exponent: a noisy pixel with hundreds of events must not overflow to inf.
double safe_exp(double v) { return std::exp(std::clamp(v, -60.0, 60.0)); }

constexpr double kMinDenominator = 1e-12;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double edi_pixel_denominator_exact(const double* t, const std::int8_t* p, std::size_t n, double t_start, double t_end,
                                   double c, double t_ref) {
  const double duration = t_end - t_start;
  if (!(duration > 0)) return 1.0;
  if (std::isnan(t_ref)) t_ref = 0.5 * (t_start + t_end);
  long s_ref = 0;
  for (std::size_t i = 0; i < n && t[i] <= t_ref; ++i) s_ref += p[i];
  // E is constant between consecutive events: sum exp(c E_k) * dt_k over the intervals.
  double acc = 0, prev = t_start;
  long s = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = std::clamp(t[i], prev, t_end);
    acc += safe_exp(c * static_cast<double>(s - s_ref)) * (ti - prev);
    s += p[i];
    prev = ti;
  }
  acc += safe_exp(c * static_cast<double>(s - s_ref)) * (t_end - prev);
  return std::max(acc / duration, kMinDenominator);
}

double edi_pixel_denominator_binned(const std::int32_t* counts, int bins, std::size_t stride, double c) {
  if (bins < 1) throw Error("edi_pixel_denominator_binned: need at least 1 bin");
  // Boundary values E(b_k), k = 0..bins, relative to the exposure start.
  double ref = 0;
  long e = 0;
  const int mid = bins / 2;
  std::vector<long> boundary(static_cast<std::size_t>(bins) + 1);
  boundary[0] = 0;
  for (int k = 1; k <= bins; ++k) {
    e += counts[static_cast<std::size_t>(k - 1) * stride];
    boundary[k] = e;
  }
  // Odd bin count: the centre lies inside bin `mid`; use the mean of its two boundaries (log domain).
  ref = (bins % 2 == 0) ? static_cast<double>(boundary[mid]) : 0.5 * (boundary[mid] + boundary[mid + 1]);
  double acc = 0;
  for (int k = 0; k <= bins; ++k) acc += safe_exp(c * (static_cast<double>(boundary[k]) - ref));
  return std::max(acc / (bins + 1), kMinDenominator);
}

std::vector<double> edi_denominators_exact(const PixelEvents& events, double c, double t_ref) {
  const std::size_t n_pix = static_cast<std::size_t>(events.width) * events.height;
  std::vector<double> d(n_pix, 1.0);
  for (std::size_t pix = 0; pix < n_pix; ++pix) {
    const std::uint32_t b = events.offsets[pix], e = events.offsets[pix + 1];
    if (b == e) continue;
    d[pix] = edi_pixel_denominator_exact(events.t.data() + b, events.p.data() + b, e - b, events.t_start, events.t_end,
                                         c, t_ref);
  }
  return d;
}

std::vector<double> edi_denominators_binned(const EventBins& bins, double c) {
  const std::size_t n_pix = static_cast<std::size_t>(bins.width) * bins.height;
  std::vector<double> d(n_pix, 1.0);
  if (bins.t_end == bins.t_start) return d;
  for (std::size_t pix = 0; pix < n_pix; ++pix)
    d[pix] = edi_pixel_denominator_binned(bins.counts.data() + pix, bins.bins, n_pix, c);
  return d;
}

std::vector<float> luminance(const io::Image& linear) {
  std::vector<float> y(static_cast<std::size_t>(linear.width) * linear.height);
  for (std::size_t i = 0; i < y.size(); ++i) {
    const float* px = linear.data.data() + 3 * i;
    y[i] = 0.2126f * px[0] + 0.7152f * px[1] + 0.0722f * px[2];
  }
  return y;
}

io::Image apply_denominators(const io::Image& blurry_linear, const std::vector<double>& denominators,
                             double saturation_linear, double log_eps) {
  const std::size_t n_pix = static_cast<std::size_t>(blurry_linear.width) * blurry_linear.height;
  if (denominators.size() != n_pix || blurry_linear.data.size() != 3 * n_pix)
    throw Error("apply_denominators: image and denominators differ in size");
  io::Image out = blurry_linear;
  const std::vector<float> grey = luminance(blurry_linear);
  for (std::size_t i = 0; i < n_pix; ++i) {
    // A saturated pixel's true brightness is unknown: the blur model does not hold there.
    if (grey[i] >= saturation_linear) continue;
    const double f = grey[i] > 0 ? edi_latent(grey[i], denominators[i], log_eps) / grey[i] : 1.0 / denominators[i];
    for (int ch = 0; ch < 3; ++ch) {
      float& v = out.data[3 * i + ch];
      v = static_cast<float>(std::clamp(v * f, 0.0, 1.0));
    }
  }
  return out;
}

EdiImageResult deblur_image(const io::Image& blurry, const io::EventStream& events, const io::Exposure& exposure,
                            const EdiOptions& options) {
  const int w = blurry.width, h = blurry.height;
  if (w <= 0 || h <= 0 || blurry.data.size() != static_cast<std::size_t>(w) * h * 3)
    throw Error("EDI of '" + exposure.name + "': empty or malformed image");
  if (options.method == EdiMethod::kBinned && options.bins < 1)
    throw Error("EDI: --bins must be >= 1, got " + std::to_string(options.bins));
  if (options.c && !(*options.c > 0))
    throw Error("EDI: contrast threshold must be > 0, got " + std::to_string(*options.c));
  if (!options.c && !(options.c_max > options.c_min && options.c_min > 0))
    throw Error("EDI: contrast search interval must satisfy 0 < c_min < c_max");

  EdiImageResult result;
  if (exposure.t_end <= exposure.t_start) {  // sharp frame: nothing to undo
    result.image = blurry;
    result.c = options.c ? *options.c : kNan;
    result.energy = kNan;
    return result;
  }

  const io::Image linear = options.srgb ? image_to_linear(blurry) : blurry;
  const PixelEvents pe = gather_pixel_events(events, exposure.t_start, exposure.t_end, w, h);
  result.events = pe.count();
  EventBins bins;
  if (options.method == EdiMethod::kBinned) bins = bin_events(pe, options.bins);
  auto denominators = [&](double c) {
    return options.method == EdiMethod::kExact ? edi_denominators_exact(pe, c) : edi_denominators_binned(bins, c);
  };

  // Energy on the grey latent image in linear light, where the events measure the edges (an
  // sRGB-encoded latent biases the estimate high); saturated pixels are masked out.
  const std::vector<float> grey = luminance(linear);
  const double sat_linear = options.srgb ? srgb_to_linear(static_cast<float>(options.saturation)) : options.saturation;
  std::vector<std::uint8_t> mask(grey.size());
  for (std::size_t i = 0; i < grey.size(); ++i) mask[i] = grey[i] < sat_linear;
  const double t_ref = 0.5 * (exposure.t_start + exposure.t_end);
  const double T = exposure.t_end - exposure.t_start;
  auto make_energy = [&](ContrastEnergyKind kind) {
    const bool ncc = kind == ContrastEnergyKind::kEventCorrelation;
    const double decay = ncc ? options.event_decay_fraction * T : options.event_decay_s;
    return ContrastEnergy(w, h,
                          kind == ContrastEnergyKind::kFarGradient
                              ? far_event_weights(pe, t_ref, options.near_fraction * T, options.far_min_events)
                          : kind == ContrastEnergyKind::kSparsity ? event_image(pe, t_ref, 1e30, true)
                                                                  : event_image(pe, t_ref, decay, ncc),
                          mask, options.tv_weight, kind, options.smooth_px);
  };
  auto phi_of = [&](const ContrastEnergy& energy) {
    return [&, e = &energy](double c) {
      const std::vector<double> d = denominators(c);
      std::vector<float> latent(grey.size());
      for (std::size_t i = 0; i < grey.size(); ++i) {
        latent[i] = mask[i] ? static_cast<float>(edi_latent(grey[i], d[i], options.log_eps)) : grey[i];
      }
      if (options.log_energy)
        for (float& v : latent) v = std::log(1e-3f + v);
      return e->evaluate(latent).energy;
    };
  };
  // kEndsFlatness: the far-gradient energy of the latent images at the exposure's start and end.
  auto ends_phi = [&]() -> std::function<double(double)> {
    auto at = [&](double tau) {
      return ContrastEnergy(w, h, far_event_weights(pe, tau, options.near_fraction * T), mask, options.tv_weight,
                            ContrastEnergyKind::kFarGradient, options.smooth_px);
    };
    auto e0 = std::make_shared<ContrastEnergy>(at(exposure.t_start));
    auto e1 = std::make_shared<ContrastEnergy>(at(exposure.t_end));
    return [&, e0, e1](double c) {
      double sum = 0;
      for (int k = 0; k < 2; ++k) {
        const std::vector<double> d = edi_denominators_exact(pe, c, k ? exposure.t_end : exposure.t_start);
        std::vector<float> latent(grey.size());
        for (std::size_t i = 0; i < grey.size(); ++i)
          latent[i] = mask[i] ? static_cast<float>(edi_latent(grey[i], d[i], options.log_eps)) : grey[i];
        if (options.log_energy)
          for (float& v : latent) v = std::log(1e-3f + v);
        sum += (k ? e1 : e0)->evaluate(latent).energy;
      }
      return sum;
    };
  };
  const bool ends = options.energy == ContrastEnergyKind::kEndsFlatness;
  const bool warp = options.energy == ContrastEnergyKind::kWarp;
  auto warp_phi = [&]() -> std::function<double(double)> {
    auto wc = std::make_shared<WarpConsistency>(pe, t_ref, mask, options.warp);
    return [&, wc](double c) {
      const std::vector<double> d = denominators(c);
      std::vector<float> latent(grey.size());
      for (std::size_t i = 0; i < grey.size(); ++i)
        latent[i] = mask[i] ? static_cast<float>(edi_latent(grey[i], d[i], options.log_eps)) : grey[i];
      return wc->evaluate(latent, c);
    };
  };
  std::unique_ptr<ContrastEnergy> energy;
  if (!ends && !warp) energy = std::make_unique<ContrastEnergy>(make_energy(options.energy));
  const std::function<double(double)> phi = ends   ? ends_phi()
                                            : warp ? warp_phi()
                                                   : std::function<double(double)>(phi_of(*energy));
  if (options.c) {
    result.c = *options.c;
    result.energy = phi(result.c);
  } else {
    auto search = [&](const std::function<double(double)>& f) {
      // In log c: the threshold is a scale, and real sensors span an order of magnitude.
      SearchResult r = golden_section_minimise([&](double lc) { return f(std::exp(lc)); }, std::log(options.c_min),
                                               std::log(options.c_max), options.search_evaluations);
      r.x = std::exp(r.x);
      return r;
    };
    SearchResult s = search(phi);
    result.energy_kind = options.energy;
    // The far-gradient energy needs pixels that saw no event near mid-exposure; under strong
    // motion almost none do and it keeps falling to the bottom of the range. A minimum at the
    // range end is no estimate: search the event-correlation energy instead
    // (docs/benchmarks.md#measurements-behind-the-codes-choices).
    if (options.energy == ContrastEnergyKind::kFarGradient &&
        s.x <= options.c_min * std::pow(options.c_max / options.c_min, 0.02)) {
      const ContrastEnergy ncc = make_energy(ContrastEnergyKind::kEventCorrelation);
      s = search(phi_of(ncc));
      result.energy_kind = ContrastEnergyKind::kEventCorrelation;
    }
    result.c = s.x;
    result.energy = s.value;
  }
  io::Image sharp = apply_denominators(linear, denominators(result.c), sat_linear, options.log_eps);
  result.image = options.srgb ? image_to_srgb(sharp) : std::move(sharp);
  return result;
}

EdiResult deblur_scene_with_events(const std::filesystem::path& scene, const EdiOptions& options) {
  const io::SceneFolder s = io::load_scene(scene);
  if (!s.events)
    throw Error((scene / "events").string() + ": scene has no events (expected events/events.h5 or events.txt)");
  if (s.events->exposures_file.empty())
    throw Error((scene / "events" / "exposures.txt").string() + ": missing (EDI needs each image's exposure window)");
  std::map<std::string, io::Exposure> by_name;
  for (const auto& e : s.events->exposures) by_name[e.name] = e;
  for (const auto& name : s.image_names)
    if (!by_name.count(name)) throw Error(s.events->exposures_file.string() + ": no exposure for image '" + name + "'");

  const io::EventStream stream = io::read_events(s.events->events_file);
  if (stream.width > 0 && (stream.width != s.width || stream.height != s.height))
    throw Error(s.events->events_file.string() + ": sensor is " + std::to_string(stream.width) + "x" +
                std::to_string(stream.height) + " but the images are " + std::to_string(s.width) + "x" +
                std::to_string(s.height));

  const int total = static_cast<int>(s.images.size());
  auto run = [&](int i, const EdiOptions& opt) {
    try {
      return deblur_image(io::read_image(s.images[i]), stream, by_name.at(s.image_names[i]), opt);
    } catch (const Error& e) {
      throw Error(s.events->events_file.string() + ", image '" + s.image_names[i] + "': " + e.what());
    }
  };
  EdiOptions final_options = options;
  if (options.share_c && !options.c) {
    std::vector<double> estimates;
    for (int i = 0; i < total; ++i) {
      const double c = run(i, options).c;
      if (std::isfinite(c)) estimates.push_back(c);
    }
    if (!estimates.empty()) {
      std::sort(estimates.begin(), estimates.end());
      const std::size_t m = estimates.size() / 2;
      final_options.c = estimates.size() % 2 ? estimates[m] : 0.5 * (estimates[m - 1] + estimates[m]);
    }
  }

  EdiResult out;
  for (int i = 0; i < total; ++i) {
    const std::string& name = s.image_names[i];
    const io::Exposure& exposure = by_name.at(name);
    const EdiImageResult r = run(i, final_options);
    EdiImage img;
    img.name = name;
    img.image = r.image;
    img.c = r.c;
    img.energy = r.energy;
    img.energy_kind = r.energy_kind;
    img.events = r.events;
    img.exposure_s = exposure.t_end - exposure.t_start;
    out.images.push_back(std::move(img));
    if (options.progress) options.progress(i + 1, total, name);
  }
  return out;
}

}  // namespace prism3d::events
