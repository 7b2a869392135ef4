// Blur-equalised images for flow between two motion-blurred views.
#include "core/sfm/cross_blur.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace prism3d::sfm {

BlurPath centred(BlurPath path) {
  if (path.empty()) return path;
  cv::Point2f c(0, 0);
  for (const auto& p : path) c += p;
  c *= 1.0f / static_cast<float>(path.size());
  for (auto& p : path) p -= c;
  return path;
}

cv::Mat path_kernel(const BlurPath& path, double scale) {
  float reach = 0;
  for (const auto& p : path) reach = std::max({reach, std::abs(p.x), std::abs(p.y)});
  const int r = static_cast<int>(std::ceil(reach * scale)) + 1;
  cv::Mat k = cv::Mat::zeros(2 * r + 1, 2 * r + 1, CV_32F);
  if (path.empty()) {
    k.at<float>(r, r) = 1;
    return k;
  }
  const float w = 1.0f / static_cast<float>(path.size());
  for (const auto& p : path) {
    // Convolution with a delta at d is correlation with a delta at -d; bilinear splat keeps
    // sub-pixel positions.
    const float x = static_cast<float>(-p.x * scale) + r, y = static_cast<float>(-p.y * scale) + r;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float ax = x - x0, ay = y - y0;
    k.at<float>(y0, x0) += w * (1 - ax) * (1 - ay);
    k.at<float>(y0, x0 + 1) += w * ax * (1 - ay);
    k.at<float>(y0 + 1, x0) += w * (1 - ax) * ay;
    k.at<float>(y0 + 1, x0 + 1) += w * ax * ay;
  }
  return k;
}

cv::Mat blur_along(const cv::Mat& img, const BlurPath& path, double scale) {
  if (path.empty()) return img;
  cv::Mat out;
  cv::filter2D(img, out, -1, path_kernel(path, scale), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  return out;
}

}  // namespace prism3d::sfm
