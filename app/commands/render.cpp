// `prism3d render RUN|PLY --camera COLMAP_MODEL --out DIR`: renders a Gaussian scene at every
// image pose of a COLMAP model (novel views along a path, another resolution, a user's cameras);
// `--path interpolate|orbit --frames N --out FILE.mp4`: a fly-through video (render_path.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/commands/commands.hpp"
#include "app/commands/render_path.hpp"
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

int render_main(Args& a) {
  const fs::path input = a.positional(0, "RUN or PLY");
  const std::string camera_dir = a.get_or("camera", "");
  const std::string out_dir = a.get_or("out", "");
  const std::string size = a.get_or("size", "");
  const int sh_degree = a.get_int("sh-degree", 3);
  const int threads = a.get_int("threads", 0);
  const render::Backend backend = a.get_choice("backend", render::Backend::kCpu);
  const bool quiet = a.flag("quiet");
  const auto path = a.get("path");
  const int frames = a.get_int("frames", 120);
  const double fps = a.get_double("fps", 24);
  int width = 0, height = 0;
  if (!size.empty() && (std::sscanf(size.c_str(), "%dx%d", &width, &height) != 2 || width < 2 || height < 2))
    throw UsageError("--size must be WxH, e.g. 640x480");
  if (path) {
    FlythroughOptions o;
    o.input = input;
    o.camera_dir = camera_dir;
    o.path = a.get_choice("path", CameraPathKind::kInterpolate);
    o.frames = frames;
    o.fps = fps;
    o.out = out_dir;
    o.width = width, o.height = height;
    o.sh_degree = sh_degree;
    o.threads = threads;
    o.backend = backend;
    o.quiet = quiet;
    a.finish();
    if (out_dir.empty()) throw UsageError("--out FILE.mp4 (or a folder for PNG frames) is required");
    const io::VideoResult r = render_flythrough(o);
    if (!quiet && r.video)
      std::printf("wrote %s (%d frames, %dx%d, %s, %.0f fps)\n", out_dir.c_str(), r.frames, r.width, r.height,
                  r.codec.c_str(), fps);
    else if (!quiet)
      std::printf("wrote %d frames (%dx%d) to %s\n", r.frames, r.width, r.height, r.frames_dir.string().c_str());
    return 0;
  }
  a.finish();
  if (camera_dir.empty() || out_dir.empty()) throw UsageError("--camera and --out are required (or --path)");
  if (sh_degree < 0 || sh_degree > 3) throw UsageError("--sh-degree must be 0..3");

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
    const math::CameraIntrinsics pinhole = scaled_intrinsics(math::undistorted_pinhole(cam_it->second), width, height);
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
         "       prism3d render RUN|PLY --path interpolate|orbit --out FILE.mp4|DIR [--frames 120]\n"
         "                      [--fps 24] [--camera COLMAP_MODEL] [--size WxH] [...]\n"
         "  Renders RUN/point_cloud.ply (or PLY) once per image of COLMAP_MODEL (cameras +\n"
         "  images, bin or txt; distorted cameras through their undistorted pinhole) and\n"
         "  writes DIR/<image name>.png. --size rescales the intrinsics.\n"
         "  --path: a fly-through of --frames frames. interpolate: a smooth constant-speed\n"
         "  path through the views in name order (a run's optimised mid-exposure poses from\n"
         "  trajectories.tum, else COLMAP_MODEL's); orbit: a circle around the scene centre,\n"
         "  inside the cameras' hull when they are inside the scene (a room). Intrinsics from\n"
         "  COLMAP_MODEL (default RUN/sparse). FILE.mp4 (.avi, .mkv, .mov): H.264 (avc1) or\n"
         "  MPEG-4 (mp4v), size rounded down to even; if no codec opens, PNG frames go to\n"
         "  FILE_frames/ (said on stderr). DIR: PNG frames frame_00000.png ...";
}

}  // namespace prism3d::app
