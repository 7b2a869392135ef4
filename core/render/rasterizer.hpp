#pragma once
// The differentiable Gaussian rasterizer interface (docs/method.md#rasterizer). The CPU reference
// (double, brute force) and the fast CPU tile rasterizer implement it; an optional CUDA one will.
//
// Conventions (gsplat-compatible): pixel centres at +0.5, eps2d = 0.3, alpha <= 0.99,
// alpha >= 1/255, transmittance stop 1e-4 (exclusive), near 0.01, 3-sigma radius, 16x16 tiles,
// front-to-back compositing, C_out = C + T_final * background.
#include <Eigen/Core>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/render/camera.hpp"
#include "core/render/gaussians.hpp"

namespace prism3d::render {

struct RenderOptions {
  int sh_degree = 3;  // active SH degree 0..3
  Eigen::Vector3f background = Eigen::Vector3f::Zero();
  float near_plane = 0.01f;
  float far_plane = 1e10f;
  float eps2d = 0.3f;
};

// Whatever an implementation keeps from forward for its backward (opaque to callers).
struct RenderState {
  virtual ~RenderState() = default;
};

// Images are row-major; color is HWC with 3 channels.
struct Render {
  int width = 0;
  int height = 0;
  std::vector<float> color;  // [H][W][3], composited over options.background
  std::vector<float> alpha;  // [H][W]    1 - T_final
  std::vector<float> depth;  // [H][W]    expected depth: sum(w_i z_i) / max(alpha, 1e-10)
  std::shared_ptr<const RenderState> state;
};

// Upstream gradients of one render; null pointers mean zero.
struct RenderGradIn {
  const float* d_color = nullptr;  // [H][W][3]
  const float* d_alpha = nullptr;  // [H][W]
  const float* d_depth = nullptr;  // [H][W]
};

struct BackwardResult {
  Eigen::Vector3f d_background = Eigen::Vector3f::Zero();
  // dL/d(delta) for the left perturbation V <- Exp(delta) V of the world-to-camera pose,
  // delta = (rho, phi); includes the mean, covariance and SH view-direction paths (docs/method.md#pose-gradients).
  Eigen::Matrix<double, 6, 1> d_pose = Eigen::Matrix<double, 6, 1>::Zero();
};

// Screen-space statistics for classic densification (ADC), accumulated by backward when given.
struct ScreenStats {
  std::vector<float> mean2d_grad_norm;  // [N] sum over calls of |dL/d mean2d| (pixels)
  std::vector<int> visible_count;       // [N] number of calls where the Gaussian had radius > 0
  std::vector<float> max_radius;        // [N] max screen radius seen (pixels)
};

// Throws prism3d::Error with one line when an SH degree, the camera or the Gaussian arrays
// cannot be rendered (every backend calls it first).
void check_render_inputs(const Gaussians& g, const Camera& cam, const RenderOptions& opt);

class Rasterizer {
 public:
  virtual ~Rasterizer() = default;

  virtual Render forward(const Gaussians& g, const Camera& cam, const RenderOptions& opt) = 0;

  // Renders n nearly identical virtual views of one exposure; implementations share culling
  // and sorting work between them where that is valid.
  virtual std::vector<Render> forward_batch(const Gaussians& g, std::span<const Camera> cams, const RenderOptions& opt);
  // forward_batch into `out`, whose image buffers are reused when their sizes match: a trainer
  // calling it every iteration then allocates (and page-faults) nothing.
  virtual void forward_batch_into(const Gaussians& g, std::span<const Camera> cams, const RenderOptions& opt,
                                  std::vector<Render>& out);

  // Adds dL/dparameters into `grads` (which must already have g's size) and returns the
  // background and pose gradients. `stats` may be null.
  virtual BackwardResult backward(const Gaussians& g, const Camera& cam, const RenderOptions& opt, const Render& fwd,
                                  const RenderGradIn& grad_in, GaussianGrads& grads, ScreenStats* stats = nullptr) = 0;

  // Which kernels run, for benchmark reports (the CPU backend: "avx2" or "avx512").
  virtual std::string kernels() const { return ""; }
};

}  // namespace prism3d::render
