#pragma once
// COLMAP models of EXIF-rotated photos, brought to the images the pipeline sees
// (docs/formats.md#exif-orientation). COLMAP 3.8 reads a JPEG's stored pixels and ignores its
// Orientation tag; every image the pipeline loads has the tag applied (core/io/image.hpp). For a
// photo stored sideways or upside down (Orientation 3, 6, 8) the model's camera, pose and 2-D
// observations are rotated with the image: the camera turns about its optical axis, so the
// model stays the same geometry, only in the displayed pixel frame.
#include <filesystem>

#include "core/io/colmap_model.hpp"

namespace prism3d::sfm {

struct OrientationReport {
  int images_rotated = 0;  // images of the model re-expressed in their displayed frame
  int cameras_added = 0;   // cameras split off a shared camera for a rotated orientation
};

enum class ModelFrame {
  kStored,    // the model is of the stored pixels (COLMAP 3.8): rotate every oriented image
  kDetected,  // rotate an image only when its camera's size is the stored one and not the displayed
              // one (Orientation 6/8); Orientation 3 keeps the size, so it is taken as stored
};

// For each image of `model` found in `image_dir` whose EXIF Orientation is 3, 6 or 8. Throws
// prism3d::Error naming the file for a mirrored Orientation (2, 4, 5, 7: no camera rotation
// makes a mirror image) and for a rotated image whose camera model has terms that do not
// rotate with it (tangential or thin-prism distortion; the supported ones are SIMPLE_PINHOLE,
// PINHOLE, SIMPLE_RADIAL and RADIAL).
OrientationReport orient_model_to_exif(io::ColmapModel& model, const std::filesystem::path& image_dir,
                                       ModelFrame frame = ModelFrame::kStored);

}  // namespace prism3d::sfm
