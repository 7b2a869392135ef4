#pragma once
// Blur-equalised images for flow between two motion-blurred views.
//
// A blurry image is its exposure-mean image convolved with its blur kernel, so two views blurred
// differently match only approximately, and dense flow between them locks onto details of each
// kernel. Blurring each view with the other's kernel gives both the same kernel (convolution
// commutes), and the flow between them matches the kernels' centroids: the exposure-mean poses.
// With the true kernels this cuts the builtin SfM's error by up to a third at levels 7-11
// (docs/benchmarks.md#the-builtin-sfms-rules); blur_path_estimation.hpp estimates them from the images.
#include <opencv2/core.hpp>
#include <vector>

namespace prism3d::sfm {

// Image-space displacement of a scene point at equally spaced instants of one exposure (px),
// taken relative to their centroid. A spatially uniform approximation of the view's blur.
using BlurPath = std::vector<cv::Point2f>;

// The path's kernel at `scale` x its pixels, flipped for cv::filter2D (which correlates):
// filter2D(img, path_kernel(p)) = img convolved with the path. Sums to 1; odd square size.
cv::Mat path_kernel(const BlurPath& path, double scale = 1.0);

// img convolved with the path's kernel (borders replicated); img itself for an empty path.
cv::Mat blur_along(const cv::Mat& img, const BlurPath& path, double scale = 1.0);

// Recentres a path on its centroid.
BlurPath centred(BlurPath path);

}  // namespace prism3d::sfm
