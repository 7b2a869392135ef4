#include "ui/scene/view_scores.hpp"

#include "core/common/error.hpp"
#include "core/io/json.hpp"

namespace prism3d::ui {

std::map<std::string, ViewScore> read_view_scores(const std::filesystem::path& metrics_json) {
  std::map<std::string, ViewScore> out;
  if (!std::filesystem::exists(metrics_json)) return out;
  const io::Json m = io::read_json_file(metrics_json);
  const io::Json* per = m.find("deblur_per_image");
  if (!per) return out;
  if (!per->is_array()) throw Error(metrics_json.string() + ": deblur_per_image is not an array");
  for (const io::Json& e : per->as_array()) {
    const io::Json* name = e.is_object() ? e.find("name") : nullptr;
    const io::Json* psnr = e.is_object() ? e.find("psnr") : nullptr;
    const io::Json* ssim = e.is_object() ? e.find("ssim") : nullptr;
    if (!name || !name->is_string() || !psnr || !psnr->is_number() || !ssim || !ssim->is_number())
      throw Error(metrics_json.string() + ": every deblur_per_image entry needs a name, psnr and ssim");
    out[name->as_string()] = ViewScore{psnr->as_number(), ssim->as_number()};
  }
  return out;
}

}  // namespace prism3d::ui
