// `prism3d bench edi`: the contrast-threshold estimate against known sensor thresholds. Scenes are
// synthesised with `synth --events` at each true threshold, with and without sensor noise, and
// every level is deblurred by EDI with the estimate (--c auto, the default) and with the truth.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands/commands.hpp"
#include "core/common/error.hpp"
#include "core/eval/image_metrics.hpp"
#include "core/events/edi.hpp"
#include "core/io/image.hpp"
#include "core/synth/generator.hpp"

namespace prism3d::app {
namespace {

namespace fs = std::filesystem;

std::vector<double> parse_double_list(const std::string& option, const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) {
      try {
        size_t used = 0;
        out.push_back(std::stod(item, &used));
        if (used != item.size() || !(out.back() > 0)) throw std::invalid_argument("bad");
      } catch (const std::exception&) {
        throw UsageError("--" + option + " expects positive numbers, got '" + item + "'");
      }
    }
  if (out.empty()) throw UsageError("--" + option + " is empty");
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

// The sensor of the "noise on" rows: v2e's mismatch, per-event noise as rpg_esim, background
// activity, leak and a few hot pixels (docs/benchmarks.md#contrast-threshold-estimate).
void set_sensor(events::EsimConfig& e, double c, bool noisy) {
  e.c_pos = e.c_neg = c;
  e.sigma_mismatch = noisy ? 0.03 : 0.0;
  e.sigma_noise = noisy ? 0.03 : 0.0;
  e.refractory_s = noisy ? 1e-4 : 0.0;
  e.shot_noise_hz = noisy ? 1.0 : 0.0;
  e.leak_hz = noisy ? 0.1 : 0.0;
  e.hot_pixel_fraction = noisy ? 1e-3 : 0.0;
  e.hot_pixel_hz = noisy ? 20.0 : 0.0;
}

struct LevelResult {
  std::vector<double> c;  // per image
  double psnr_est = 0, psnr_true = 0, psnr_blurry = 0;
  std::vector<double> sweep_psnr;  // at each --sweep value
};

double mean_psnr(const fs::path& scene, const events::EdiResult& r, double* blurry_psnr) {
  double p = 0, b = 0;
  int n = 0;
  for (const auto& img : r.images) {
    const io::Image gt = io::read_image(scene / "gt" / "sharp" / img.name);
    const io::Image blurry = io::read_image(scene / "images" / img.name);
    p += eval::psnr(gt.width, gt.height, img.image.data.data(), gt.data.data());
    b += eval::psnr(gt.width, gt.height, blurry.data.data(), gt.data.data());
    ++n;
  }
  if (blurry_psnr) *blurry_psnr = n ? b / n : 0;
  return n ? p / n : 0;
}

}  // namespace

int bench_edi(Args& a) {
  const auto out = a.get("out");
  const std::vector<double> cs = parse_double_list("c", a.get_or("c", "0.1,0.2,0.3,0.5"));
  const std::vector<std::string> presets = a.get_list("presets", "room,forward,object");
  const std::vector<int> levels = parse_int_list("levels", a.get_or("levels", "7,9,11"), 1);
  const std::vector<std::string> noises = a.get_list("noise", "off,on");
  const int views = a.get_int("views", 10);
  const std::string size = a.get_or("size", "120x90");
  const int seed = a.get_int("seed", 1);
  const bool markdown = a.flag("markdown");
  std::vector<double> sweep;
  if (auto s = a.get("sweep")) sweep = parse_double_list("sweep", *s);
  events::EdiOptions edi;
  edi.energy = a.get_choice("energy", edi.energy);
  edi.log_eps = a.get_double("log-eps", edi.log_eps);
  edi.smooth_px = a.get_double("smooth", edi.smooth_px);
  edi.warp.smooth_px = a.get_double("warp-smooth", edi.warp.smooth_px);
  edi.warp.tile = a.get_int("warp-tile", edi.warp.tile);
  edi.c_min = a.get_double("c-min", edi.c_min);
  edi.near_fraction = a.get_double("near", edi.near_fraction);
  edi.c_max = a.get_double("c-max", edi.c_max);
  const bool zero_phase = a.flag("zero-phase");
  const bool curves_flag = a.flag("curves");
  edi.log_energy = a.flag("log-energy");
  edi.far_min_events = a.get_int("far-min-events", edi.far_min_events);
  a.get("threads");
  a.finish();
  if (!out) throw UsageError("bench edi: --out DIR is required (scenes are kept there and reused)");
  for (const auto& n : noises)
    if (n != "off" && n != "on") throw UsageError("--noise expects off and/or on, got '" + n + "'");
  int w = 0, h = 0;
  if (std::sscanf(size.c_str(), "%dx%d", &w, &h) != 2 || w < 8 || h < 8)
    throw UsageError("--size expects WxH, got '" + size + "'");

  if (markdown) {
    std::printf("| preset | level | noise | true c | median c (IQR) | EDI PSNR at estimate | at true c | blurry |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
  }
  int total = 0, within_c = 0, within_psnr = 0;
  for (const std::string& preset : presets)
    for (const std::string& noise : noises)
      for (double c : cs) {
        char tag[64];
        std::snprintf(tag, sizeof tag, "c%.3g_%s_s%d_%dx%d_v%d%s", c, noise.c_str(), seed, w, h, views,
                      zero_phase ? "_z" : "");
        const fs::path dir = fs::path(*out) / tag;
        bool have = true;
        for (int l : levels) have = have && fs::exists(dir / (preset + "_L" + std::to_string(l)) / "scene.json");
        if (!have) {
          synth::SynthOptions so;
          so.out = dir;
          so.preset = preset;
          so.views = views;
          so.test_views = 0;
          so.levels = levels;
          so.width = w;
          so.height = h;
          so.seed = static_cast<std::uint64_t>(seed);
          so.points = 100;
          so.events = true;
          set_sensor(so.esim, c, noise == "on");
          so.esim.random_reset_phase = !zero_phase;
          synth::generate(so);
        }
        for (int l : levels) {
          const fs::path scene = dir / (preset + "_L" + std::to_string(l));
          LevelResult r;
          events::EdiOptions est = edi;
          const events::EdiResult auto_r = events::deblur_scene_with_events(scene, est);
          for (const auto& img : auto_r.images)
            if (std::isfinite(img.c)) r.c.push_back(img.c);
          r.psnr_est = mean_psnr(scene, auto_r, &r.psnr_blurry);
          events::EdiOptions truth = edi;
          truth.c = c;
          r.psnr_true = mean_psnr(scene, events::deblur_scene_with_events(scene, truth), nullptr);
          std::vector<events::EdiResult> curves;
          for (double sc : sweep) {
            events::EdiOptions fixed = edi;
            fixed.c = sc;
            curves.push_back(events::deblur_scene_with_events(scene, fixed));
            r.sweep_psnr.push_back(mean_psnr(scene, curves.back(), nullptr));
          }
          if (curves_flag)
            for (size_t im = 0; im < std::min<size_t>(4, auto_r.images.size()); ++im) {
              std::fprintf(stderr, "%s L%d c=%.2f img %zu est %.3f:", preset.c_str(), l, c, im, auto_r.images[im].c);
              for (size_t k = 0; k < sweep.size(); ++k) {
                const auto& img = curves[k].images[im];
                const io::Image gt = io::read_image(scene / "gt" / "sharp" / img.name);
                std::fprintf(stderr, " %.2f:%.4g/%.2f", sweep[k], img.energy,
                             eval::psnr(gt.width, gt.height, img.image.data.data(), gt.data.data()));
              }
              std::fprintf(stderr, "\n");
            }
          const double med = median(r.c);
          const bool ok_c = std::abs(med - c) <= 0.1 * c, ok_p = r.psnr_est >= r.psnr_true - 0.3;
          ++total;
          within_c += ok_c;
          within_psnr += ok_p;
          if (markdown) {
            const char* bc = ok_c ? "" : "**";
            const char* bp = ok_p ? "" : "**";
            std::printf("| %s | %d | %s | %.2f | %s%.3f%s (%.3f–%.3f) | %s%.2f%s | %.2f | %.2f |\n", preset.c_str(), l,
                        noise.c_str(), c, bc, med, bc, quantile(r.c, 0.25), quantile(r.c, 0.75), bp, r.psnr_est, bp,
                        r.psnr_true, r.psnr_blurry);
          } else {
            std::printf(
                "{\"preset\":\"%s\",\"level\":%d,\"noise\":\"%s\",\"c_true\":%.3f,\"c_median\":%.4f,"
                "\"c_q25\":%.4f,\"c_q75\":%.4f,\"psnr_estimate\":%.3f,\"psnr_true_c\":%.3f,\"psnr_blurry\":%.3f",
                preset.c_str(), l, noise.c_str(), c, med, quantile(r.c, 0.25), quantile(r.c, 0.75), r.psnr_est,
                r.psnr_true, r.psnr_blurry);
            if (!sweep.empty()) {
              std::printf(",\"sweep\":{");
              for (size_t k = 0; k < sweep.size(); ++k)
                std::printf("%s\"%.3g\":%.3f", k ? "," : "", sweep[k], r.sweep_psnr[k]);
              std::printf("}");
            }
            std::printf("}\n");
          }
          std::fflush(stdout);
        }
      }
  std::fprintf(stderr, "bench edi: %d configurations, median c within 10 %%: %d, EDI within 0.3 dB: %d\n", total,
               within_c, within_psnr);
  return 0;
}

}  // namespace prism3d::app
