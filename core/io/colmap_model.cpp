// Entry points of the COLMAP model I/O: format selection and model-folder discovery.
#include "core/io/colmap_model.hpp"

#include "core/common/error.hpp"
#include "core/io/colmap_detail.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

namespace {
bool has_model(const fs::path& dir, const char* ext) {
  std::error_code ec;
  return fs::is_regular_file(dir / (std::string("cameras") + ext), ec);
}
void require_files(const fs::path& dir, const char* ext) {
  for (const char* base : {"cameras", "images", "points3D"}) {
    const fs::path p = dir / (std::string(base) + ext);
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      throw Error(p.string() + ": file not found (a COLMAP model needs cameras, images and points3D" + ext + ")");
  }
}
}  // namespace

ColmapModel read_colmap_model(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(dir.string() + ": expected a COLMAP model directory");
  if (has_model(dir, ".bin")) {
    require_files(dir, ".bin");
    return detail::read_colmap_binary(dir);
  }
  if (has_model(dir, ".txt")) {
    require_files(dir, ".txt");
    return detail::read_colmap_text(dir);
  }
  throw Error(dir.string() + ": no COLMAP model (expected cameras.bin or cameras.txt)");
}

ColmapModel read_colmap_model_binary(const fs::path& dir) {
  require_files(dir, ".bin");
  return detail::read_colmap_binary(dir);
}

ColmapModel read_colmap_model_text(const fs::path& dir) {
  require_files(dir, ".txt");
  return detail::read_colmap_text(dir);
}

bool is_colmap_model_dir(const fs::path& dir) { return has_model(dir, ".bin") || has_model(dir, ".txt"); }

fs::path find_colmap_model_dir(const fs::path& scene_dir) {
  for (const fs::path& d : {scene_dir / "sparse" / "0", scene_dir / "sparse"})
    if (is_colmap_model_dir(d)) return d;
  return {};
}

const ColmapImage* find_image_by_name(const ColmapModel& model, const std::string& name) {
  for (const auto& [id, im] : model.images)
    if (im.name == name) return &im;
  return nullptr;
}

}  // namespace prism3d::io
