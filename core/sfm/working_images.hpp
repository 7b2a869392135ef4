#pragma once
// The images every correspondence search of the builtin SfM sees: resized to the working
// resolution, grey and low-passed (and the colour ones the points take their colours from).
#include <opencv2/core.hpp>
#include <vector>

#include "core/io/image.hpp"

namespace prism3d::sfm {

struct WorkingImages {
  std::vector<cv::Mat> grey;    // CV_8U
  std::vector<cv::Mat> colour;  // CV_8UC3, RGB
  double sx = 1, sy = 1;        // full = working * s
};

// The images at longest side max_side, their grey versions low-passed by a Gaussian of sigma
// presmooth px after the resize. Throws prism3d::Error when the images differ in size.
WorkingImages to_working(const std::vector<io::Image>& images, int max_side, double presmooth);

}  // namespace prism3d::sfm
