#include "core/sfm/init_images.hpp"

#include <fstream>

#include "core/common/error.hpp"
#include "core/io/exif.hpp"
#include "core/sfm/import_model.hpp"

namespace prism3d::sfm {
namespace fs = std::filesystem;

namespace {
io::ExifInfo exif_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> buf(1 << 17);  // APP1 is at most 64 KiB, after APP0 and friends
  in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  buf.resize(static_cast<size_t>(std::max<std::streamsize>(0, in.gcount())));
  return io::read_exif(buf.data(), buf.size());
}
}  // namespace

InitImages load_init_images(const std::vector<fs::path>& paths, int min_side) {
  InitImages out;
  if (paths.empty()) return out;
  const io::ImageSize first = io::read_image_size(paths.front());
  for (const auto& p : paths) {
    const io::ImageSize s = io::read_image_size(p);
    if (s.width != first.width || s.height != first.height)
      throw Error(p.string() + ": image is " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                  " (as displayed), expected " + std::to_string(first.width) + "x" + std::to_string(first.height) +
                  " like " + paths.front().filename().string() + "; the images of one scene share one camera");
  }
  out.full_width = first.width;
  out.full_height = first.height;
  out.factor = min_side > 0 ? io::reduction_factor(first, min_side) : 1;
  const io::ExifInfo exif = exif_of(paths.front());
  out.focal = focal_prior(exif, first.width, first.height);
  out.camera_exif = !exif.make.empty() || !exif.model.empty();
  for (const auto& p : paths) {
    io::Image img = out.factor > 1 ? io::read_image_reduced(p, out.factor) : io::read_image(p);
    if (img.width * out.factor != first.width || img.height * out.factor != first.height)
      throw Error(p.string() + ": decoded to " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                  ", but its header says " + std::to_string(first.width) + "x" + std::to_string(first.height));
    out.images.push_back(std::move(img));
    out.names.push_back(p.filename().string());
  }
  return out;
}

void scale_model_to_full(io::ColmapModel& model, int factor, int full_width, int full_height) {
  if (factor == 1) return;
  for (auto& [id, cam] : model.cameras) cam = rescale_camera(cam, full_width, full_height);
  for (auto& [id, im] : model.images)
    for (auto& xy : im.xys) xy *= factor;
  for (auto& [id, pt] : model.points) pt.error *= factor;  // reprojection error in full-size pixels
}

}  // namespace prism3d::sfm
