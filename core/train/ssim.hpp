#pragma once
// Fast SSIM for the training loss and its analytic gradient w.r.t. the rendered image.
// Definition (docs/method.md#ssim): 11x11 Gaussian window (sigma 1.5, normalised 1-D kernel, separable),
// per channel, C1 = 0.01^2, C2 = 0.03^2, mean of the SSIM map over all pixels and channels.
// Border: zero padding, "same" output size (5 px), like Inria 3DGS `ssim()`. With zero padding
// the blur matrix is symmetric, so the backward applies the very same blur to the adjoints.
//
// Images are interleaved (HWC), row-major. The workspace is kept between calls so the trainer
// does not allocate every iteration; one object is not safe to use from two threads at once.
#include <vector>

namespace prism3d::train {

inline constexpr int kSsimWindow = 11;
inline constexpr double kSsimSigma = 1.5;
inline constexpr double kSsimC1 = 0.01 * 0.01;
inline constexpr double kSsimC2 = 0.03 * 0.03;

// The normalised 1-D Gaussian taps (size kSsimWindow).
std::vector<double> ssim_gaussian_taps();

template <typename T>
class FastSsim {
 public:
  // Returns mean SSIM(x, y). If d_x is not null, adds grad_scale * dSSIM/dx into d_x
  // (so the loss passes grad_scale = -lambda for lambda * (1 - SSIM)). y is the fixed target.
  double compute(int width, int height, int channels, const T* x, const T* y, T* d_x = nullptr, T grad_scale = T(1));

 private:
  // One streaming pass over the rows: horizontal blurs go into 11-row rings, so the working
  // set stays in cache (about 0.5 MB at 512x384) instead of a dozen full-image buffers.
  void ensure_size(int width, int channels);
  void hblur_row(const T* padded, T* out) const;                   // padded: row_ + 2 * pad_ values
  void vblur_row(const T* ring, int r, int height, T* out) const;  // ring of 11 rows

  T taps_[kSsimWindow];
  bool taps_ready_ = false;
  std::size_t row_ = 0;  // width * channels
  std::size_t pad_ = 0;  // radius * channels
  int channels_ = 0;
  std::vector<T> in_pad_;   // one zero-padded input row (x, y or a product)
  std::vector<T> g_pad_;    // 3 zero-padded rows: dSSIM/d(mu_x), d(E[x^2]), d(E[xy])
  std::vector<T> ring_a_;   // 5 maps x 11 rows: horizontal blurs of x, y, x^2, y^2, xy
  std::vector<T> ring_b_;   // 3 maps x 11 rows: horizontal blurs of the g rows
  std::vector<T> v_;        // 5 rows: vertical results
  std::vector<T> col_sum_;  // per-column running sum of the SSIM map
};

extern template class FastSsim<float>;
extern template class FastSsim<double>;

}  // namespace prism3d::train
