#include "core/events/edi_report.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/eval/image_metrics.hpp"
#include "core/io/image.hpp"
#include "core/io/json.hpp"

namespace prism3d::events {
namespace fs = std::filesystem;

EdiReport write_edi_report(const fs::path& scene, const fs::path& out_dir, const EdiResult& result,
                           const EdiOptions& options, const fs::path& json_path) {
  const bool binned = options.method == EdiMethod::kBinned;
  io::Json report = io::Json::object();
  report["scene"] = scene.string();
  report["method"] = binned ? "binned" : "exact";
  if (binned) report["bins"] = options.bins;
  report["c"] = options.c ? io::Json(*options.c) : io::Json(options.share_c ? "scene" : "auto");
  report["space"] = options.srgb ? "linear" : "display";
  io::Json images = io::Json::array();
  const fs::path sharp_dir = scene / "gt" / "sharp";
  EdiReport r;
  std::vector<double> cs;
  for (const auto& img : result.images) {
    io::Json e = io::Json::object();
    e["name"] = img.name;
    e["c"] = img.c;
    e["energy"] = img.energy;
    e["energy_kind"] = enum_to_string(img.energy_kind);
    e["events"] = static_cast<double>(img.events);
    e["exposure_s"] = img.exposure_s;
    if (std::isfinite(img.c)) cs.push_back(img.c);
    if (fs::is_regular_file(sharp_dir / img.name)) {
      const io::Image gt = io::read_image(sharp_dir / img.name);
      const io::Image blurry = io::read_image(scene / "images" / img.name);
      if (gt.width == img.image.width && gt.height == img.image.height) {
        const int w = gt.width, h = gt.height;
        const double p = eval::psnr(w, h, img.image.data.data(), gt.data.data());
        const double s = eval::ssim(w, h, img.image.data.data(), gt.data.data());
        const double ip = eval::psnr(w, h, blurry.data.data(), gt.data.data());
        const double is = eval::ssim(w, h, blurry.data.data(), gt.data.data());
        e["psnr"] = p;
        e["ssim"] = s;
        e["input_psnr"] = ip;
        e["input_ssim"] = is;
        if (std::isfinite(p) && std::isfinite(ip)) {
          r.mean_psnr += p;
          r.mean_input_psnr += ip;
          r.mean_ssim += s;
          r.mean_input_ssim += is;
          ++r.n_gt;
        }
      }
    }
    images.push_back(std::move(e));
  }
  report["images"] = std::move(images);
  io::Json mean = io::Json::object();
  r.n_c = static_cast<int>(cs.size());
  if (r.n_c) {
    for (double c : cs) r.mean_c += c;
    r.mean_c /= r.n_c;
    std::sort(cs.begin(), cs.end());
    const size_t m = cs.size() / 2;
    r.median_c = cs.size() % 2 ? cs[m] : 0.5 * (cs[m - 1] + cs[m]);
    // The spread of the per-image estimates: quartiles (linear interpolation) and extremes.
    auto quantile = [&](double q) {
      const double pos = q * (cs.size() - 1);
      const size_t i = static_cast<size_t>(pos);
      return i + 1 < cs.size() ? cs[i] + (pos - i) * (cs[i + 1] - cs[i]) : cs[i];
    };
    r.q25_c = quantile(0.25);
    r.q75_c = quantile(0.75);
    mean["c"] = r.mean_c;
    mean["median_c"] = r.median_c;
    mean["c_q25"] = r.q25_c;
    mean["c_q75"] = r.q75_c;
    mean["c_min"] = cs.front();
    mean["c_max"] = cs.back();
  }
  if (r.n_gt) {
    r.mean_psnr /= r.n_gt;
    r.mean_ssim /= r.n_gt;
    r.mean_input_psnr /= r.n_gt;
    r.mean_input_ssim /= r.n_gt;
    mean["psnr"] = r.mean_psnr;
    mean["ssim"] = r.mean_ssim;
    mean["input_psnr"] = r.mean_input_psnr;
    mean["input_ssim"] = r.mean_input_ssim;
  }
  report["mean"] = std::move(mean);
  fs::create_directories(json_path.parent_path());
  io::write_json_file(json_path, report);
  return r;
}

EdiThresholds read_edi_thresholds(const fs::path& json_path) {
  const io::Json j = io::read_json_file(json_path);
  EdiThresholds t;
  if (const io::Json* images = j.find("images"))
    for (const io::Json& e : images->as_array()) {
      const io::Json *c = e.find("c"), *name = e.find("name");
      if (c && name && c->is_number() && std::isfinite(c->as_number()))
        t.per_image.emplace_back(name->as_string(), c->as_number());
    }
  if (const io::Json* mean = j.find("mean")) {
    auto get = [&](const char* key, double& v) {
      if (const io::Json* x = mean->find(key); x && x->is_number()) v = x->as_number();
    };
    get("median_c", t.median_c);
    get("c_q25", t.q25_c);
    get("c_q75", t.q75_c);
    get("c_min", t.min_c);
    get("c_max", t.max_c);
  }
  return t;
}

}  // namespace prism3d::events
