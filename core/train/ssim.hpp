#pragma once
// Fast SSIM for the training loss and its analytic gradient w.r.t. the rendered image.
// Definition (docs/method.md#ssim): 11x11 Gaussian window (sigma 1.5, normalised 1-D kernel, separable),
// per channel, C1 = 0.01^2, C2 = 0.03^2, mean of the SSIM map over all pixels and channels.
// Border: zero padding, "same" output size (5 px), like Inria 3DGS `ssim()`. With zero padding
// the blur matrix is symmetric, so the backward applies the very same blur to the adjoints.
//
// Images are interleaved (HWC), row-major. The workspace is kept between calls so the trainer
// does not allocate every iteration; one object is not safe to use from two threads at once.
//
// Threads: the image is cut into bands of rows, each streamed by its own thread with a 10-row
// halo (5 for the moments, 5 more for the adjoint blur) recomputed on both sides. Every output
// value is computed by the same instructions in the same order as in one band, and the map is
// summed column by column in row order afterwards, so the result is bitwise the same for any
// number of bands (tests/core/train/ssim_test.cpp).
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

  // Bands of rows processed in parallel: 0 (default) uses OpenMP's thread count, 1 is the plain
  // single streaming pass. Images under 32 rows a band use fewer bands.
  void set_threads(int threads) { threads_ = threads; }

 private:
  // One band's streaming state: horizontal blurs go into 11-row rings, so the working set
  // stays in cache (about 0.5 MB at 512x384) instead of a dozen full-image buffers.
  struct Band {
    std::vector<T> in_pad;  // one zero-padded input row (x, y or a product)
    std::vector<T> g_pad;   // 3 zero-padded rows: dSSIM/d(mu_x), d(E[x^2]), d(E[xy])
    std::vector<T> ring_a;  // 5 maps x 11 rows: horizontal blurs of x, y, x^2, y^2, xy
    std::vector<T> ring_b;  // 3 maps x 11 rows: horizontal blurs of the g rows
    std::vector<T> v;       // 5 rows: vertical results
    std::vector<T> halo;    // one map row of the halo (its gradient is needed, not its value)
  };
  void ensure_size(int width, int channels, int bands);
  void hblur_row(const T* padded, T* out) const;                   // padded: row_ + 2 * pad_ values
  void vblur_row(const T* ring, int r, int height, T* out) const;  // ring of 11 rows
  // Map rows [q0, q1) into map_ and, when d_x is set, gradient rows [q0, q1) into d_x.
  void run_band(Band& b, int q0, int q1, int height, const T* x, const T* y, T* d_x, T grad_scale, T inv_m);

  T taps_[kSsimWindow];
  bool taps_ready_ = false;
  int threads_ = 0;
  std::size_t row_ = 0;  // width * channels
  std::size_t pad_ = 0;  // radius * channels
  int channels_ = 0;
  std::vector<Band> bands_;
  std::vector<T> map_;      // [H][row]: the SSIM map, summed per column in row order at the end
  std::vector<T> col_sum_;  // [row]
};

extern template class FastSsim<float>;
extern template class FastSsim<double>;

}  // namespace prism3d::train
