#include "core/train/ssim.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace prism3d::train {

namespace {
constexpr int kRadius = kSsimWindow / 2;
}

std::vector<double> ssim_gaussian_taps() {
  std::vector<double> w(kSsimWindow);
  double sum = 0.0;
  for (int k = 0; k < kSsimWindow; ++k) {
    const double d = k - kRadius;
    w[k] = std::exp(-d * d / (2.0 * kSsimSigma * kSsimSigma));
    sum += w[k];
  }
  for (double& v : w) v /= sum;
  return w;
}

template <typename T>
void FastSsim<T>::ensure_size(int width, int channels) {
  if (!taps_ready_) {
    const auto w = ssim_gaussian_taps();
    for (int k = 0; k < kSsimWindow; ++k) taps_[k] = static_cast<T>(w[k]);
    taps_ready_ = true;
  }
  const std::size_t row = std::size_t(width) * channels;
  if (row == row_ && channels == channels_) return;
  row_ = row;
  channels_ = channels;
  pad_ = std::size_t(kRadius) * channels;
  in_pad_.assign(row + 2 * pad_, T(0));
  g_pad_.assign(3 * (row + 2 * pad_), T(0));
  ring_a_.assign(5 * kSsimWindow * row, T(0));
  ring_b_.assign(3 * kSsimWindow * row, T(0));
  v_.assign(5 * row, T(0));
  col_sum_.assign(row, T(0));
}

// out[j] = sum_k w_k src_k[j] over the 11 taps, written out so that the compiler keeps the
// sum in registers and vectorises over j.
template <typename T>
void weighted_sum_11(std::size_t n, const T* const* src, const T* w, T* __restrict o) {
  const T* __restrict s0 = src[0];
  const T* __restrict s1 = src[1];
  const T* __restrict s2 = src[2];
  const T* __restrict s3 = src[3];
  const T* __restrict s4 = src[4];
  const T* __restrict s5 = src[5];
  const T* __restrict s6 = src[6];
  const T* __restrict s7 = src[7];
  const T* __restrict s8 = src[8];
  const T* __restrict s9 = src[9];
  const T* __restrict s10 = src[10];
  const T w0 = w[0], w1 = w[1], w2 = w[2], w3 = w[3], w4 = w[4], w5 = w[5];
  const T w6 = w[6], w7 = w[7], w8 = w[8], w9 = w[9], w10 = w[10];
  for (std::size_t j = 0; j < n; ++j)
    o[j] = w0 * s0[j] + w1 * s1[j] + w2 * s2[j] + w3 * s3[j] + w4 * s4[j] + w5 * s5[j] + w6 * s6[j] + w7 * s7[j] +
           w8 * s8[j] + w9 * s9[j] + w10 * s10[j];
}

// Horizontal pass with zero padding: out(c) = sum_k w_k in(c + k - 5), per channel.
template <typename T>
void FastSsim<T>::hblur_row(const T* padded, T* out) const {
  const T* src[kSsimWindow];
  for (int k = 0; k < kSsimWindow; ++k) src[k] = padded + std::size_t(k) * channels_;
  weighted_sum_11<T>(row_, src, taps_, out);
}

// Vertical pass for output row r from a ring holding rows r-5..r+5 at slot (row mod 11); rows
// outside the image are the zero padding and are skipped.
template <typename T>
void FastSsim<T>::vblur_row(const T* ring, int r, int height, T* out) const {
  const std::size_t row = row_;
  const int k0 = std::max(0, kRadius - r);
  const int k1 = std::min(kSsimWindow, height - r + kRadius);
  if (k0 == 0 && k1 == kSsimWindow) {
    const T* src[kSsimWindow];
    for (int k = 0; k < kSsimWindow; ++k) src[k] = ring + std::size_t((r + k - kRadius) % kSsimWindow) * row;
    weighted_sum_11<T>(row, src, taps_, out);
    return;
  }
  T* __restrict o = out;
  {
    const T wk = taps_[k0];
    const T* __restrict src = ring + std::size_t((r + k0 - kRadius) % kSsimWindow) * row;
    for (std::size_t j = 0; j < row; ++j) o[j] = wk * src[j];
  }
  for (int k = k0 + 1; k < k1; ++k) {
    const T wk = taps_[k];
    const T* __restrict src = ring + std::size_t((r + k - kRadius) % kSsimWindow) * row;
    for (std::size_t j = 0; j < row; ++j) o[j] += wk * src[j];
  }
}

// One row of the SSIM map: adds S to acc and writes dS/d(mu_x), dS/dE[x^2], dS/dE[xy]
// (scaled by inv_m) for the backward.
template <typename T>
void ssim_map_row(std::size_t n, const T* __restrict mx, const T* __restrict my, const T* __restrict exx,
                  const T* __restrict eyy, const T* __restrict exy, T inv_m, T* __restrict acc, T* __restrict g_mu,
                  T* __restrict g_xx, T* __restrict g_xy) {
  const T c1 = static_cast<T>(kSsimC1);
  const T c2 = static_cast<T>(kSsimC2);
  for (std::size_t j = 0; j < n; ++j) {
    const T a1 = 2 * mx[j] * my[j] + c1;
    const T a2 = 2 * (exy[j] - mx[j] * my[j]) + c2;
    const T b1 = mx[j] * mx[j] + my[j] * my[j] + c1;
    const T b2 = (exx[j] - mx[j] * mx[j]) + (eyy[j] - my[j] * my[j]) + c2;
    const T ib1 = T(1) / b1;
    const T ib2 = T(1) / b2;
    const T s = a1 * a2 * ib1 * ib2;
    acc[j] += s;
    // S = A1 A2 / (B1 B2) as a function of (mu_x, E[x^2], E[xy]) with mu_y, E[y^2] fixed:
    // dA1/dmu = 2 mu_y, dA2/dmu = -2 mu_y, dB1/dmu = 2 mu_x, dB2/dmu = -2 mu_x,
    // dA2/dE[xy] = 2, dB2/dE[x^2] = 1.
    const T d_a1 = a2 * ib1 * ib2;
    const T d_a2 = a1 * ib1 * ib2;
    const T d_b1 = -s * ib1;
    const T d_b2 = -s * ib2;
    g_mu[j] = inv_m * (2 * my[j] * (d_a1 - d_a2) + 2 * mx[j] * (d_b1 - d_b2));
    g_xx[j] = inv_m * d_b2;
    g_xy[j] = inv_m * 2 * d_a2;
  }
}

template <typename T>
double FastSsim<T>::compute(int width, int height, int channels, const T* x, const T* y, T* d_x, T grad_scale) {
  if (width <= 0 || height <= 0 || channels <= 0) throw std::invalid_argument("FastSsim: image size must be positive");
  ensure_size(width, channels);
  const std::size_t row = row_, padw = row_ + 2 * pad_;
  const std::size_t ring_stride = std::size_t(kSsimWindow) * row;
  std::fill(col_sum_.begin(), col_sum_.end(), T(0));

  // Horizontal blurs of input row r's five moment rows into ring A.
  auto feed = [&](int r) {
    const std::size_t slot = std::size_t(r % kSsimWindow) * row;
    const T* __restrict xr = x + std::size_t(r) * row;
    const T* __restrict yr = y + std::size_t(r) * row;
    T* __restrict p = in_pad_.data() + pad_;
    for (int m = 0; m < 5; ++m) {
      switch (m) {
        case 0:
          for (std::size_t j = 0; j < row; ++j) p[j] = xr[j];
          break;
        case 1:
          for (std::size_t j = 0; j < row; ++j) p[j] = yr[j];
          break;
        case 2:
          for (std::size_t j = 0; j < row; ++j) p[j] = xr[j] * xr[j];
          break;
        case 3:
          for (std::size_t j = 0; j < row; ++j) p[j] = yr[j] * yr[j];
          break;
        default:
          for (std::size_t j = 0; j < row; ++j) p[j] = xr[j] * yr[j];
          break;
      }
      hblur_row(in_pad_.data(), ring_a_.data() + m * ring_stride + slot);
    }
  };

  // dSSIM/dx for row q = G * g_mu + 2 x (G * g_xx) + y (G * g_xy): with zero padding the blur
  // matrix is symmetric, so the adjoint blur is the blur itself.
  auto emit_gradient = [&](int q) {
    for (int m = 0; m < 3; ++m) vblur_row(ring_b_.data() + m * ring_stride, q, height, v_.data() + m * row);
    const T* __restrict bmu = v_.data();
    const T* __restrict bxx = v_.data() + row;
    const T* __restrict bxy = v_.data() + 2 * row;
    const T* __restrict xr = x + std::size_t(q) * row;
    const T* __restrict yr = y + std::size_t(q) * row;
    T* __restrict dr = d_x + std::size_t(q) * row;
    for (std::size_t j = 0; j < row; ++j) dr[j] += grad_scale * (bmu[j] + 2 * xr[j] * bxx[j] + yr[j] * bxy[j]);
  };

  const T inv_m = T(1) / static_cast<T>(row * height);
  int fed = 0;
  for (int p = 0; p < height; ++p) {
    while (fed <= std::min(height - 1, p + kRadius)) feed(fed++);
    for (int m = 0; m < 5; ++m) vblur_row(ring_a_.data() + m * ring_stride, p, height, v_.data() + m * row);
    ssim_map_row<T>(row, v_.data(), v_.data() + row, v_.data() + 2 * row, v_.data() + 3 * row, v_.data() + 4 * row,
                    inv_m, col_sum_.data(), g_pad_.data() + pad_, g_pad_.data() + padw + pad_,
                    g_pad_.data() + 2 * padw + pad_);
    if (!d_x) continue;
    const std::size_t slot = std::size_t(p % kSsimWindow) * row;
    for (int m = 0; m < 3; ++m) hblur_row(g_pad_.data() + m * padw, ring_b_.data() + m * ring_stride + slot);
    if (p >= kRadius) emit_gradient(p - kRadius);
  }
  if (d_x)
    for (int q = std::max(0, height - kRadius); q < height; ++q) emit_gradient(q);

  double total = 0.0;
  for (T v : col_sum_) total += static_cast<double>(v);
  return total / static_cast<double>(row * height);
}

template class FastSsim<float>;
template class FastSsim<double>;

}  // namespace prism3d::train
