#pragma once
// Undistortion of distorted COLMAP cameras to PINHOLE for training: the new intrinsics keep the
// focal length(s) and crop to the largest axis-aligned rectangle whose every pixel has a source
// inside the original image (no invalid pixels, like getOptimalNewCameraMatrix with alpha = 0),
// and remap maps built with our own project/unproject so every model works.
#include <opencv2/core.hpp>

#include "core/math/camera_models.hpp"

namespace prism3d::math {

struct UndistortOptions {
  // The output may be larger than the input (barrel distortion); cap each side at this factor.
  double max_size_factor = 2.0;
};

struct UndistortMaps {
  CameraIntrinsics pinhole;                 // PINHOLE (fx, fy, cx, cy), same camera_id
  cv::Mat map_x, map_y;                     // CV_32FC1, pinhole.height × pinhole.width, source pixel indices
  bool identity = false;                    // the input was already (SIMPLE_)PINHOLE: remapping is a copy
  int source_width = 0, source_height = 0;  // size of the distorted images
};

// PINHOLE intrinsics only (what the maps would use), without building the maps.
CameraIntrinsics undistorted_pinhole(const CameraIntrinsics& cam, const UndistortOptions& options = {});
UndistortMaps make_undistort_maps(const CameraIntrinsics& cam, const UndistortOptions& options = {});
// Bilinear remap of an image of the distorted camera's size (any depth/channels OpenCV remaps).
cv::Mat undistort_image(const cv::Mat& image, const UndistortMaps& maps);

}  // namespace prism3d::math
