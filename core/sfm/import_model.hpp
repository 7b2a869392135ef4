#pragma once
// Imports a COLMAP/VGGSfM model given by the user and rescales its intrinsics (and 2D points)
// when it was estimated at another resolution than the images (VGGSfM works at 1024 px).
#include <filesystem>

#include "core/io/colmap_model.hpp"

namespace prism3d::sfm {

struct ImportReport {
  int cameras_rescaled = 0;
  int images_matched = 0;  // model images whose name exists in the image folder
};

// Scales a camera made for model_w x model_h to image_w x image_h. Same aspect ratio: f, cx, cy
// scale per axis. A square model of a non-square image is taken as VGGSfM's centred padding:
// s = max(W,H)/w and the principal point is shifted by the padding.
math::CameraIntrinsics rescale_camera(const math::CameraIntrinsics& camera, int image_w, int image_h);

// Rescales every camera of model to the size of its images in image_dir (read from the file
// headers); observations are rescaled the same way. Throws prism3d::Error naming the model
// when no model image exists in image_dir.
ImportReport fit_model_to_images(io::ColmapModel& model, const std::filesystem::path& image_dir);

}  // namespace prism3d::sfm
