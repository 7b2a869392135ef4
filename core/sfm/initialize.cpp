// Dispatch of the initialization methods (the builtin SfM is in builtin_sfm.cpp).
#include "core/sfm/initialize.hpp"

#include <chrono>

#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "core/io/scene.hpp"
#include "core/sfm/colmap_runner.hpp"
#include "core/sfm/import_model.hpp"
#include "core/sfm/init_images.hpp"
#include "core/sfm/model_conversion.hpp"
#include "core/sfm/model_orientation.hpp"
#include "core/sfm/stage_timer.hpp"

namespace prism3d::sfm {
namespace fs = std::filesystem;

std::vector<fs::path> scene_image_paths(const fs::path& scene) {
  auto paths = io::list_images(scene / "images");
  if (paths.empty()) paths = io::list_images(scene);
  if (paths.empty()) throw Error(scene.string() + ": no PNG/JPEG images in images/ or in the folder itself");
  return paths;
}

namespace {
void log_rotated(const OrientationReport& r, const InitOptions& options) {
  if (r.images_rotated > 0 && !options.quiet)
    logf(LogLevel::kInfo, "[init] %d image(s) rotated to their EXIF Orientation (%d camera(s) added)", r.images_rotated,
         r.cameras_added);
}
}  // namespace

InitResult initialize(const fs::path& scene, const InitOptions& options) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  InitResult result;
  switch (options.method) {
    case InitMethod::kBuiltin: {
      const auto paths = scene_image_paths(scene);
      // Blur paths given in full-resolution pixels keep the images at full size.
      InitImages in = load_init_images(paths, options.flow.blur_paths.empty() ? options.flow.max_side : 0);
      if (!options.quiet && in.factor > 1)
        logf(LogLevel::kInfo, "[init] %zu images of %dx%d decoded at 1/%d (%dx%d)", paths.size(), in.full_width,
             in.full_height, in.factor, in.images[0].width, in.images[0].height);
      InitOptions o = options;
      if (o.reconstruction.focal_px <= 0) {
        if (in.focal) {
          o.reconstruction.focal_px = in.focal->px;
          if (!options.quiet)
            logf(LogLevel::kInfo, "[init] focal %.1f px from EXIF (%s)", in.focal->px, in.focal->source.c_str());
        } else if (!options.quiet) {
          logf(LogLevel::kInfo,
               "[init] %s: no focal length in EXIF (FocalLengthIn35mmFilm, or FocalLength with "
               "FocalPlaneXResolution): estimating it from the best pairs",
               paths.front().filename().string().c_str());
        }
      }
      if (o.reconstruction.camera_from_exif && in.camera_exif &&
          o.reconstruction.camera_model == math::CameraModel::kPinhole) {
        o.reconstruction.camera_model = math::CameraModel::kSimpleRadial;
        if (!options.quiet)
          log_line(LogLevel::kInfo,
                   "[init] camera model simple_radial: the EXIF names a camera (--camera pinhole to keep a pinhole)");
      }
      o.reconstruction.focal_px /= in.factor;
      result = initialize_builtin(in.images, in.names, o);
      scale_model_to_full(result.model, in.factor, in.full_width, in.full_height);
      fill_model_stats(result);
      break;
    }
    case InitMethod::kColmap: {
      const auto paths = scene_image_paths(scene);
      ColmapRunOptions c;
      c.binary = options.colmap.binary;
      c.sequential = options.colmap.sequential_matcher;
      c.keep_workspace = options.colmap.keep_workspace;
      c.threads = init_threads(options);
      StageTimer timer(result.stats.timings, options.quiet);
      c.log = [&](const std::string& line) { timer.log(line); };
      result.model = run_colmap(paths.front().parent_path(), c);
      log_rotated(orient_model_to_exif(result.model, paths.front().parent_path(), ModelFrame::kStored), options);
      result.stats.method = "colmap";
      result.stats.total_images = static_cast<int>(paths.size());
      fill_model_stats(result);
      timer.stage("colmap", std::to_string(result.stats.registered_images) + "/" +
                                std::to_string(result.stats.total_images) + " images registered");
      break;
    }
    case InitMethod::kImport: {
      const auto paths = scene_image_paths(scene);
      const fs::path dir = options.import.model.empty() ? io::find_colmap_model_dir(scene) : options.import.model;
      if (dir.empty() || !io::is_colmap_model_dir(dir))
        throw Error("import: no COLMAP model in " + (dir.empty() ? (scene / "sparse").string() : dir.string()) +
                    " (give one with --model DIR)");
      result.model = io::read_colmap_model(dir);
      log_rotated(orient_model_to_exif(result.model, paths.front().parent_path(), ModelFrame::kDetected), options);
      const ImportReport rep = fit_model_to_images(result.model, paths.front().parent_path());
      result.stats.method = "import";
      result.stats.total_images = static_cast<int>(paths.size());
      fill_model_stats(result);
      result.stats.registered_images = rep.images_matched;
      if (!options.quiet)
        logf(LogLevel::kInfo, "[init] imported %s: %d images matched, %d camera(s) rescaled", dir.c_str(),
             rep.images_matched, rep.cameras_rescaled);
      break;
    }
  }
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace prism3d::sfm
