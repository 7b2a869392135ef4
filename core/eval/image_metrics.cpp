#include "core/eval/image_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace prism3d::eval {

namespace {

constexpr int kWindow = 11;
constexpr int kRadius = kWindow / 2;
constexpr double kSigma = 1.5;
constexpr double kC1 = 0.01 * 0.01;
constexpr double kC2 = 0.03 * 0.03;

void check_size(int width, int height, int channels) {
  if (width <= 0 || height <= 0 || channels <= 0)
    throw std::invalid_argument("image metrics: width, height and channels must be positive");
}

std::vector<double> gaussian_taps() {
  std::vector<double> w(kWindow);
  double sum = 0.0;
  for (int k = 0; k < kWindow; ++k) {
    const double d = k - kRadius;
    w[k] = std::exp(-d * d / (2.0 * kSigma * kSigma));
    sum += w[k];
  }
  for (double& v : w) v /= sum;
  return w;
}

// Separable Gaussian blur of a planar (H x W) image with zero padding; "same" size output.
// For kValid the caller only reads the interior, where padding plays no part.
std::vector<double> blur(const std::vector<double>& img, int width, int height, const std::vector<double>& w) {
  std::vector<double> tmp(img.size(), 0.0), out(img.size(), 0.0);
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) {
      double s = 0.0;
      for (int k = 0; k < kWindow; ++k) {
        const int cc = c + k - kRadius;
        if (cc >= 0 && cc < width) s += w[k] * img[std::size_t(r) * width + cc];
      }
      tmp[std::size_t(r) * width + c] = s;
    }
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) {
      double s = 0.0;
      for (int k = 0; k < kWindow; ++k) {
        const int rr = r + k - kRadius;
        if (rr >= 0 && rr < height) s += w[k] * tmp[std::size_t(rr) * width + c];
      }
      out[std::size_t(r) * width + c] = s;
    }
  return out;
}

}  // namespace

double mse_clamped(int width, int height, const float* a, const float* b, int channels) {
  check_size(width, height, channels);
  const std::size_t n = std::size_t(width) * height * channels;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = std::clamp(double(a[i]), 0.0, 1.0) - std::clamp(double(b[i]), 0.0, 1.0);
    sum += d * d;
  }
  return sum / static_cast<double>(n);
}

double psnr(int width, int height, const float* a, const float* b, int channels) {
  const double mse = mse_clamped(width, height, a, b, channels);
  if (mse <= 0.0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(1.0 / mse);
}

double ssim(int width, int height, const float* a, const float* b, int channels, SsimBorder border) {
  check_size(width, height, channels);
  if (border == SsimBorder::kValid && (width < kWindow || height < kWindow))
    throw std::invalid_argument("ssim (valid): the image must be at least 11x11 pixels");
  const auto w = gaussian_taps();
  const std::size_t np = std::size_t(width) * height;
  const int r0 = border == SsimBorder::kValid ? kRadius : 0;
  const int c0 = r0;
  const int r1 = border == SsimBorder::kValid ? height - kRadius : height;
  const int c1 = border == SsimBorder::kValid ? width - kRadius : width;

  double total = 0.0;
  std::vector<double> x(np), y(np), xx(np), yy(np), xy(np);
  for (int ch = 0; ch < channels; ++ch) {
    for (std::size_t p = 0; p < np; ++p) {
      x[p] = a[p * channels + ch];
      y[p] = b[p * channels + ch];
      xx[p] = x[p] * x[p];
      yy[p] = y[p] * y[p];
      xy[p] = x[p] * y[p];
    }
    const auto mx = blur(x, width, height, w);
    const auto my = blur(y, width, height, w);
    const auto exx = blur(xx, width, height, w);
    const auto eyy = blur(yy, width, height, w);
    const auto exy = blur(xy, width, height, w);
    for (int r = r0; r < r1; ++r)
      for (int c = c0; c < c1; ++c) {
        const std::size_t p = std::size_t(r) * width + c;
        const double vx = exx[p] - mx[p] * mx[p];
        const double vy = eyy[p] - my[p] * my[p];
        const double cxy = exy[p] - mx[p] * my[p];
        total +=
            ((2 * mx[p] * my[p] + kC1) * (2 * cxy + kC2)) / ((mx[p] * mx[p] + my[p] * my[p] + kC1) * (vx + vy + kC2));
      }
  }
  const double count = double(r1 - r0) * double(c1 - c0) * channels;
  return total / count;
}

}  // namespace prism3d::eval
