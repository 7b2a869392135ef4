// Default forward_batch(_into): one forward per camera (implementations override them to share work).
#include "core/render/rasterizer.hpp"

namespace prism3d::render {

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
