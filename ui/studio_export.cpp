#include "ui/studio_export.hpp"

#include <algorithm>

namespace prism3d::ui {

render::Gaussians apply_crop(const render::Gaussians& g, const CropBox& box) {
  if (!box.enabled) return g;
  std::vector<size_t> keep;
  for (size_t i = 0; i < g.size(); ++i) {
    const float* m = &g.means[3 * i];
    if (m[0] >= box.min.x() && m[1] >= box.min.y() && m[2] >= box.min.z() && m[0] <= box.max.x() &&
        m[1] <= box.max.y() && m[2] <= box.max.z())
      keep.push_back(i);
  }
  render::Gaussians out;
  out.resize(keep.size());
  const bool rest = g.sh_rest.size() == g.size() * render::kShRestCoeffs * 3;
  for (size_t k = 0; k < keep.size(); ++k) {
    const size_t i = keep[k];
    std::copy_n(&g.means[3 * i], 3, &out.means[3 * k]);
    std::copy_n(&g.quats[4 * i], 4, &out.quats[4 * k]);
    std::copy_n(&g.log_scales[3 * i], 3, &out.log_scales[3 * k]);
    out.opacity_logits[k] = g.opacity_logits[i];
    std::copy_n(&g.sh0[3 * i], 3, &out.sh0[3 * k]);
    if (rest)
      std::copy_n(&g.sh_rest[i * render::kShRestCoeffs * 3], render::kShRestCoeffs * 3,
                  &out.sh_rest[k * render::kShRestCoeffs * 3]);
    else
      std::fill_n(&out.sh_rest[k * render::kShRestCoeffs * 3], render::kShRestCoeffs * 3, 0.0f);
  }
  return out;
}

}  // namespace prism3d::ui
