// Default forward_batch(_into): one forward per camera (implementations override them to share work),
// and the input check every backend runs.
#include "core/render/rasterizer.hpp"

#include "core/common/error.hpp"

namespace prism3d::render {

void check_render_inputs(const Gaussians& g, const Camera& cam, const RenderOptions& opt) {
  if (opt.sh_degree < 0 || opt.sh_degree > 3) throw Error("render: sh_degree must be 0..3");
  if (cam.width <= 0 || cam.height <= 0) throw Error("render: camera has no pixels");
  const std::size_t n = g.size();
  if (g.means.size() != 3 * n || g.quats.size() != 4 * n || g.log_scales.size() != 3 * n || g.sh0.size() != 3 * n ||
      g.sh_rest.size() != std::size_t(kShRestCoeffs) * 3 * n)
    throw Error("render: Gaussian arrays have inconsistent sizes");
}

std::vector<Render> Rasterizer::forward_batch(const Gaussians& g, std::span<const Camera> cams,
                                              const RenderOptions& opt) {
  std::vector<Render> out;
  out.reserve(cams.size());
  for (const Camera& c : cams) out.push_back(forward(g, c, opt));
  return out;
}

void Rasterizer::forward_batch_into(const Gaussians& g, std::span<const Camera> cams, const RenderOptions& opt,
                                    std::vector<Render>& out) {
  out = forward_batch(g, cams, opt);
}

}  // namespace prism3d::render
