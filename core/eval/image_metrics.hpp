#pragma once
// Full-reference image metrics for evaluation (docs/method.md#image-metrics): PSNR and SSIM on float RGB
// images, HWC interleaved, row-major, values nominally in [0, 1].
//
// SSIM: 11x11 Gaussian window (sigma 1.5), per channel, C1 = 0.01^2, C2 = 0.03^2, mean over
// the map and the channels, computed in double. Border handling:
//   kZeroSame (default) — zero padding, map of the image's size: the same definition as the
//     training loss (train/ssim) and Inria 3DGS `metrics.py`, so the two agree to rounding.
//   kValid — only windows that lie fully inside the image (fused-ssim "valid",
//     pytorch_msssim / torchmetrics-like); needs width, height >= 11.
#include <cstddef>

namespace prism3d::eval {

enum class SsimBorder { kZeroSame, kValid };

// MSE of the images clamped to [0, 1], over all pixels and channels.
double mse_clamped(int width, int height, const float* a, const float* b, int channels = 3);

// 10 log10(1 / MSE) on images clamped to [0, 1]; +infinity for identical images.
double psnr(int width, int height, const float* a, const float* b, int channels = 3);

// Mean SSIM(a, b); symmetric in a and b. Throws std::invalid_argument for an empty image or a
// kValid request on an image smaller than the window.
double ssim(int width, int height, const float* a, const float* b, int channels = 3,
            SsimBorder border = SsimBorder::kZeroSame);

}  // namespace prism3d::eval
