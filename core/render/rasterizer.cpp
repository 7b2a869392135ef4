// Default forward_batch: one forward per camera (implementations override it to share work).
#include "core/render/rasterizer.hpp"

namespace prism3d::render {

std::vector<Render> Rasterizer::forward_batch(const Gaussians& g, std::span<const Camera> cams,
                                              const RenderOptions& opt) {
  std::vector<Render> out;
  out.reserve(cams.size());
  for (const Camera& c : cams) out.push_back(forward(g, c, opt));
  return out;
}

}  // namespace prism3d::render
