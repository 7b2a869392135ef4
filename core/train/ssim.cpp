#include "core/train/ssim.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>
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
void FastSsim<T>::ensure_size(int width, int channels, int bands) {
  if (!taps_ready_) {
    const auto w = ssim_gaussian_taps();
    for (int k = 0; k < kSsimWindow; ++k) taps_[k] = static_cast<T>(w[k]);
    taps_ready_ = true;
  }
  const std::size_t row = std::size_t(width) * channels;
  if (row != row_ || channels != channels_) bands_.clear();
  row_ = row;
  channels_ = channels;
  pad_ = std::size_t(kRadius) * channels;
  while (int(bands_.size()) < bands) {
    Band b;
    b.in_pad.assign(row + 2 * pad_, T(0));
    b.g_pad.assign(3 * (row + 2 * pad_), T(0));
    b.ring_a.assign(5 * kSsimWindow * row, T(0));
    b.ring_b.assign(3 * kSsimWindow * row, T(0));
    b.v.assign(5 * row, T(0));
    b.halo.assign(row, T(0));
    bands_.push_back(std::move(b));
  }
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
void FastSsim<T>::run_band(Band& b, int q0, int q1, int height, const T* x, const T* y, T* d_x, T grad_scale, T inv_m) {
  const std::size_t row = row_, padw = row_ + 2 * pad_;
  const std::size_t ring_stride = std::size_t(kSsimWindow) * row;
  // Gradient rows [q0, q1) need map rows [q0 - 5, q1 + 5), which need input rows 5 further out.
  const int p0 = d_x ? std::max(0, q0 - kRadius) : q0;
  const int p1 = d_x ? std::min(height, q1 + kRadius) : q1;

  // Horizontal blurs of input row r's five moment rows into ring A.
  auto feed = [&](int r) {
    const std::size_t slot = std::size_t(r % kSsimWindow) * row;
    const T* __restrict xr = x + std::size_t(r) * row;
    const T* __restrict yr = y + std::size_t(r) * row;
    T* __restrict p = b.in_pad.data() + pad_;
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
      hblur_row(b.in_pad.data(), b.ring_a.data() + m * ring_stride + slot);
    }
  };

  // dSSIM/dx for row q = G * g_mu + 2 x (G * g_xx) + y (G * g_xy): with zero padding the blur
  // matrix is symmetric, so the adjoint blur is the blur itself.
  auto emit_gradient = [&](int q) {
    for (int m = 0; m < 3; ++m) vblur_row(b.ring_b.data() + m * ring_stride, q, height, b.v.data() + m * row);
    const T* __restrict bmu = b.v.data();
    const T* __restrict bxx = b.v.data() + row;
    const T* __restrict bxy = b.v.data() + 2 * row;
    const T* __restrict xr = x + std::size_t(q) * row;
    const T* __restrict yr = y + std::size_t(q) * row;
    T* __restrict dr = d_x + std::size_t(q) * row;
    for (std::size_t j = 0; j < row; ++j) dr[j] += grad_scale * (bmu[j] + 2 * xr[j] * bxx[j] + yr[j] * bxy[j]);
  };

  int fed = std::max(0, p0 - kRadius);
  for (int p = p0; p < p1; ++p) {
    while (fed <= std::min(height - 1, p + kRadius)) feed(fed++);
    for (int m = 0; m < 5; ++m) vblur_row(b.ring_a.data() + m * ring_stride, p, height, b.v.data() + m * row);
    T* map_row = map_.data() + std::size_t(p) * row;
    // Halo rows are computed for their gradient only; the band that owns them stores them.
    if (p < q0 || p >= q1) map_row = b.halo.data();
    std::fill(map_row, map_row + row, T(0));
    ssim_map_row<T>(row, b.v.data(), b.v.data() + row, b.v.data() + 2 * row, b.v.data() + 3 * row, b.v.data() + 4 * row,
                    inv_m, map_row, b.g_pad.data() + pad_, b.g_pad.data() + padw + pad_,
                    b.g_pad.data() + 2 * padw + pad_);
    if (!d_x) continue;
    const std::size_t slot = std::size_t(p % kSsimWindow) * row;
    for (int m = 0; m < 3; ++m) hblur_row(b.g_pad.data() + m * padw, b.ring_b.data() + m * ring_stride + slot);
    const int q = p - kRadius;
    if (q >= q0 && q < q1) emit_gradient(q);
  }
  if (d_x)
    for (int q = std::max(q0, p1 - kRadius); q < q1; ++q) emit_gradient(q);
}

template <typename T>
double FastSsim<T>::compute(int width, int height, int channels, const T* x, const T* y, T* d_x, T grad_scale) {
  if (width <= 0 || height <= 0 || channels <= 0) throw std::invalid_argument("FastSsim: image size must be positive");
  const int threads = threads_ > 0 ? threads_ : omp_get_max_threads();
  const int n_bands = std::max(1, std::min(threads, height / 32));
  ensure_size(width, channels, n_bands);
  const std::size_t row = row_;
  map_.resize(row * std::size_t(height));
  const T inv_m = T(1) / static_cast<T>(row * height);
#pragma omp parallel for num_threads(n_bands) schedule(static, 1) if (n_bands > 1)
  for (int k = 0; k < n_bands; ++k) {
    const int q0 = int(std::int64_t(height) * k / n_bands), q1 = int(std::int64_t(height) * (k + 1) / n_bands);
    run_band(bands_[k], q0, q1, height, x, y, d_x, grad_scale, inv_m);
  }
  // Column sums in row order, as a single streaming pass accumulates them.
  std::vector<T>& col_sum = col_sum_;
  col_sum.assign(row, T(0));
  for (int p = 0; p < height; ++p) {
    const T* __restrict m = map_.data() + std::size_t(p) * row;
    T* __restrict c = col_sum.data();
    for (std::size_t j = 0; j < row; ++j) c[j] += m[j];
  }
  double total = 0.0;
  for (std::size_t j = 0; j < row; ++j) total += static_cast<double>(col_sum[j]);
  return total / static_cast<double>(row * height);
}

template class FastSsim<float>;
template class FastSsim<double>;

}  // namespace prism3d::train
