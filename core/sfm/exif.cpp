// The focal prior from EXIF tags: physical focal length and pixel pitch first, 35 mm equivalent next.
#include "core/sfm/exif.hpp"

#include <cmath>
#include <cstdio>

namespace prism3d::sfm {

std::optional<FocalPrior> focal_prior(const io::ExifInfo& exif, int width, int height) {
  if (width <= 0 || height <= 0) return std::nullopt;
  const bool swap = io::orientation_swaps_axes(exif.orientation);
  const double stored_w = swap ? height : width;
  char buf[160];
  if (exif.focal_mm && exif.focal_plane_x_res) {
    if (const auto unit = io::focal_plane_unit_mm(exif.focal_plane_unit)) {
      const double px_per_mm = *exif.focal_plane_x_res / *unit;
      const double scale = exif.pixel_x_dimension ? stored_w / *exif.pixel_x_dimension : 1.0;
      const double f = *exif.focal_mm * px_per_mm * scale;
      if (std::isfinite(f) && f > 0) {
        std::snprintf(buf, sizeof buf, "FocalLength %.2f mm at %.1f px/mm (FocalPlaneXResolution)%s", *exif.focal_mm,
                      px_per_mm * scale, exif.pixel_x_dimension ? ", scaled to the image width" : "");
        return FocalPrior{f, buf};
      }
    }
  }
  if (exif.focal_35mm) {
    const double diagonal = std::hypot(double(width), double(height));
    const double f = *exif.focal_35mm * diagonal / std::hypot(36.0, 24.0);
    std::snprintf(buf, sizeof buf, "FocalLengthIn35mmFilm %.0f mm", *exif.focal_35mm);
    return FocalPrior{f, buf};
  }
  return std::nullopt;
}

std::optional<FocalPrior> focal_prior_from_file(const std::filesystem::path& image, int width, int height) {
  return focal_prior(io::read_exif_file(image), width, height);
}

}  // namespace prism3d::sfm
