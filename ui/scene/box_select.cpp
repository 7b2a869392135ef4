#include "ui/scene/box_select.hpp"

#include "core/render/gaussian_rows.hpp"

#include <algorithm>

namespace prism3d::ui {

std::vector<std::uint8_t> select_in_rect(const render::Gaussians& g, const render::Camera& cam, PixelRect rect,
                                         const std::vector<std::uint8_t>& selectable,
                                         const std::vector<std::uint8_t>& current, bool add, float near_plane) {
  const size_t n = g.size();
  std::vector<std::uint8_t> out(n, 0);
  if (add && current.size() == n) out = current;
  const double x0 = std::min(rect.x0, rect.x1), x1 = std::max(rect.x0, rect.x1);
  const double y0 = std::min(rect.y0, rect.y1), y1 = std::max(rect.y0, rect.y1);
  const bool masked = selectable.size() == n;
  for (size_t i = 0; i < n; ++i) {
    if (masked && !selectable[i]) continue;
    const Eigen::Vector3d m(g.means[3 * i], g.means[3 * i + 1], g.means[3 * i + 2]);
    const Eigen::Vector3d p = cam.R * m + cam.t;
    if (!(p.z() > near_plane)) continue;
    // Continuous pixel coordinates (pixel i spans [i, i+1)), as in the rasterizer and ImGui.
    const double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
    if (u >= x0 && u <= x1 && v >= y0 && v <= y1) out[i] = 1;
  }
  return out;
}

std::vector<std::uint8_t> carry_selection(const std::vector<std::uint8_t>& mask, const render::Gaussians* made_on,
                                          const render::Gaussians& now) {
  if (!made_on || mask.size() != made_on->size()) return {};
  if (made_on == &now) return mask;
  if (!made_on->has_ids() || !now.has_ids()) return mask.size() == now.size() ? mask : std::vector<std::uint8_t>{};
  return render::rows_with_ids(now, render::ids_of_rows(*made_on, mask));
}

}  // namespace prism3d::ui
