#pragma once
// The plain double-precision rasterizer: brute force over all Gaussians for every pixel, no
// tiles beyond the tile-rectangle visibility rule. It defines the semantics the fast CPU (and a
// CUDA) rasterizer must reproduce, and is itself checked against finite differences.
#include "core/render/rasterizer.hpp"

namespace prism3d::render {

class ReferenceRasterizer final : public Rasterizer {
 public:
  // The forward images before rounding to float (finite-difference tests need them).
  struct ImagesD {
    std::vector<double> color, alpha, depth;
  };
  ImagesD forward_double(const Gaussians& g, const Camera& cam, const RenderOptions& opt) const;

  Render forward(const Gaussians& g, const Camera& cam, const RenderOptions& opt) override;
  BackwardResult backward(const Gaussians& g, const Camera& cam, const RenderOptions& opt, const Render& fwd,
                          const RenderGradIn& grad_in, GaussianGrads& grads, ScreenStats* stats = nullptr) override;
};

}  // namespace prism3d::render
