#pragma once
// Image (float RGB in [0, 1]) to an OpenCV BGR matrix of 8 or 16 bits: clamped, scaled and
// rounded to nearest, as every file we write (PNG, JPEG, video frames) stores it.
#include <opencv2/core.hpp>

#include "core/io/image.hpp"

namespace prism3d::io {

cv::Mat to_bgr_mat(const Image& image, int bits = 8);

}  // namespace prism3d::io
