#include "core/sfm/working_images.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/common/error.hpp"

namespace prism3d::sfm {

WorkingImages to_working(const std::vector<io::Image>& images, int max_side, double presmooth) {
  WorkingImages w;
  const int W = images.front().width, H = images.front().height;
  const double s = std::max(1.0, static_cast<double>(std::max(W, H)) / std::max(16, max_side));
  const cv::Size size(std::max(16, static_cast<int>(std::lround(W / s))),
                      std::max(16, static_cast<int>(std::lround(H / s))));
  w.sx = static_cast<double>(W) / size.width;
  w.sy = static_cast<double>(H) / size.height;
  for (const auto& img : images) {
    if (img.width != W || img.height != H)
      throw Error("builtin SfM: all images must have one size (" + std::to_string(W) + "x" + std::to_string(H) +
                  "), got " + std::to_string(img.width) + "x" + std::to_string(img.height));
    cv::Mat rgb(img.height, img.width, CV_32FC3, const_cast<float*>(img.data.data()));
    cv::Mat small, rgb8, grey;
    if (size.width != W || size.height != H)
      cv::resize(rgb, small, size, 0, 0, cv::INTER_AREA);
    else
      small = rgb;
    small.convertTo(rgb8, CV_8UC3, 255.0);
    cv::cvtColor(rgb8, grey, cv::COLOR_RGB2GRAY);
    if (presmooth > 0) cv::GaussianBlur(grey, grey, cv::Size(0, 0), presmooth);
    w.grey.push_back(grey);
    w.colour.push_back(rgb8);
  }
  return w;
}

}  // namespace prism3d::sfm
