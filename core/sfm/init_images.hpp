#pragma once
// The photos the builtin SfM starts from: checked for one common size from their headers, then
// decoded one at a time at a reduced size when they are much larger than the working resolution
// (a folder of 24 MP photos never sits in memory at full size), with the focal prior of the
// first one's EXIF. The model made from them is scaled back to the full size.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"
#include "core/sfm/exif.hpp"

namespace prism3d::sfm {

struct InitImages {
  std::vector<io::Image> images;  // at 1/factor of the full size
  std::vector<std::string> names;
  int full_width = 0, full_height = 0;  // as displayed (EXIF Orientation applied)
  int factor = 1;                       // io::reduction_factor(full size, min_side)
  std::optional<FocalPrior> focal;      // full resolution, from the first image's EXIF
  bool camera_exif = false;             // the first image's EXIF names a camera (Make or Model)
};

// min_side: the longest side the reduced images keep at least (the SfM's working side); 0: no
// reduction. Throws prism3d::Error naming the file that is unreadable or of another size.
InitImages load_init_images(const std::vector<std::filesystem::path>& paths, int min_side);

// A model made from images reduced by `factor`, in the coordinates of the full-size images
// (cameras and 2D observations scaled; distortion coefficients are in normalised coordinates
// and stay as they are).
void scale_model_to_full(io::ColmapModel& model, int factor, int full_width, int full_height);

}  // namespace prism3d::sfm
