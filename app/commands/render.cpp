// `prism3d render RUN|PLY --camera COLMAP_MODEL --out DIR`: renders a Gaussian scene at every
// image pose of a COLMAP model (novel views along a path, another resolution, a user's cameras).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/commands/commands.hpp"
#include "core/common/error.hpp"
#include "core/common/progress.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"
#include "core/io/ply.hpp"
#include "core/math/render_camera.hpp"
#include "core/math/undistort.hpp"
#include "core/render/rasterizer_factory.hpp"

namespace prism3d::app {
namespace {
namespace fs = std::filesystem;

fs::path scene_ply(const fs::path& in) {
  if (fs::is_directory(in)) {
    const fs::path p = in / "point_cloud.ply";
    if (!fs::exists(p)) throw Error(in.string() + ": no point_cloud.ply (is it a finished run folder?)");
    return p;
  }
  if (!fs::exists(in)) throw Error(in.string() + ": no such file or run folder");
  return in;
}

// COLMAP stores intrinsics at the resolution the model was made at; --size rescales them.
math::CameraIntrinsics scaled(math::CameraIntrinsics pinhole, int width, int height) {
  if (width <= 0) return pinhole;
  const double sx = static_cast<double>(width) / pinhole.width, sy = static_cast<double>(height) / pinhole.height;
  auto& p = pinhole.params;
  if (pinhole.model == math::CameraModel::kSimplePinhole) {
    if (std::abs(sx - sy) > 1e-3) throw UsageError("--size changes the aspect ratio of a SIMPLE_PINHOLE camera");
    p = {p[0] * sx, p[1] * sx, p[2] * sy};
  } else {
    p = {p[0] * sx, p[1] * sy, p[2] * sx, p[3] * sy};
  }
  pinhole.width = static_cast<std::uint64_t>(width);
  pinhole.height = static_cast<std::uint64_t>(height);
  return pinhole;
}

int render_main(Args& a) {
  const fs::path input = a.positional(0, "RUN or PLY");
  const std::string camera_dir = a.get_or("camera", "");
  const std::string out_dir = a.get_or("out", "");
  const std::string size = a.get_or("size", "");
  const int sh_degree = a.get_int("sh-degree", 3);
  const int threads = a.get_int("threads", 0);
  const render::Backend backend = a.get_choice("backend", render::Backend::kCpu);
  const bool quiet = a.flag("quiet");
  a.finish();
  if (camera_dir.empty() || out_dir.empty()) throw UsageError("--camera and --out are required");
  if (sh_degree < 0 || sh_degree > 3) throw UsageError("--sh-degree must be 0..3");
  int width = 0, height = 0;
  if (!size.empty() && std::sscanf(size.c_str(), "%dx%d", &width, &height) != 2)
    throw UsageError("--size must be WxH, e.g. 640x480");

  io::PlyGaussians ply = io::read_gaussian_ply(scene_ply(input));
  const io::ColmapModel model = io::read_colmap_model(camera_dir);
  if (model.images.empty()) throw Error(camera_dir + ": the model has no images (no poses to render)");
  fs::create_directories(out_dir);
  auto rast = render::make_rasterizer(backend, threads);
  render::RenderOptions opt;
  opt.sh_degree = std::min(sh_degree, ply.sh_degree);
  Progress bar("render", static_cast<long>(model.images.size()), quiet);
  long done = 0;
  for (const auto& [id, im] : model.images) {
    auto cam_it = model.cameras.find(im.camera_id);
    if (cam_it == model.cameras.end())
      throw Error(camera_dir + ": image " + im.name + " refers to missing camera " + std::to_string(im.camera_id));
    // Distorted models are rendered through their undistorted pinhole (what 3DGS trains on).
    const math::CameraIntrinsics pinhole = scaled(math::undistorted_pinhole(cam_it->second), width, height);
    const render::Camera cam = math::to_render_camera(pinhole, im.qvec, im.tvec);
    render::Render r = rast->forward(ply.gaussians, cam, opt);
    io::Image img;
    img.width = r.width;
    img.height = r.height;
    img.data = std::move(r.color);
    for (float& v : img.data) v = std::clamp(v, 0.0f, 1.0f);
    fs::path name = fs::path(im.name).filename();
    if (name.extension() != ".png") name.replace_extension(".png");
    io::write_image(fs::path(out_dir) / name, img);
    bar.update(++done);
  }
  bar.finish();
  if (!quiet) std::printf("rendered %zu views to %s\n", model.images.size(), out_dir.c_str());
  return 0;
}

}  // namespace

int render_command(Args& a) { return render_main(a); }
std::string render_usage() {
  return "usage: prism3d render RUN|PLY --camera COLMAP_MODEL --out DIR [--size WxH]\n"
         "                      [--sh-degree 3] [--threads N] [--backend cpu|vulkan|auto] [--quiet]\n"
         "  Renders RUN/point_cloud.ply (or PLY) once per image of COLMAP_MODEL (cameras +\n"
         "  images, bin or txt; distorted cameras through their undistorted pinhole) and\n"
         "  writes DIR/<image name>.png. --size rescales the intrinsics.";
}

}  // namespace prism3d::app
