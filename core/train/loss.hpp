#pragma once
// Training objective (docs/method.md#losses): photometric L = (1 - lambda) L1 + lambda (1 - SSIM) between the
// blurred render and the observed blurry image (lambda = 0.2), and the 3DGS-MCMC regularisers
// opacity_reg * mean_i sigmoid(l_i) + scale_reg * mean_{i,k} exp(log s_ik).
#include <vector>

#include "core/render/gaussians.hpp"
#include "core/train/ssim.hpp"

namespace prism3d::train {

struct PhotometricLossResult {
  double value = 0.0;          // (1 - lambda) * l1 + lambda * (1 - ssim)
  double l1 = 0.0;             // mean |x - y| over pixels and channels
  double ssim = 0.0;           // mean SSIM (zero "same" padding)
  std::vector<float> d_image;  // dL/d(rendered image), HWC, same size as the image
};

class PhotometricLoss {
 public:
  explicit PhotometricLoss(float ssim_lambda = 0.2f) : lambda_(ssim_lambda) {}

  // `rendered` and `target` are HWC RGB (3 channels). The gradient is returned in d_image.
  PhotometricLossResult compute(int width, int height, const float* rendered, const float* target);
  // compute() into `out`, reusing its gradient buffer (the trainer's every-iteration call).
  void compute_into(int width, int height, const float* rendered, const float* target, PhotometricLossResult& out);

  float ssim_lambda() const { return lambda_; }

 private:
  float lambda_;
  FastSsim<float> ssim_;
};

struct RegulariserResult {
  double value = 0.0;    // total added to the loss
  double opacity = 0.0;  // mean sigmoid(logit) (unweighted)
  double scale = 0.0;    // mean exp(log_scale) (unweighted)
};

// Adds the regulariser gradients into grads.opacity_logits / grads.log_scales (grads must have
// g's size). Empty scenes give zero.
RegulariserResult add_mcmc_regularisers(const render::Gaussians& g, float opacity_reg, float scale_reg,
                                        render::GaussianGrads& grads);

}  // namespace prism3d::train
