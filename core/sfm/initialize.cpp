// Dispatch of the initialization methods (the builtin SfM is in builtin_sfm.cpp).
#include "core/sfm/initialize.hpp"

#include <chrono>

#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "core/io/scene.hpp"
#include "core/sfm/colmap_runner.hpp"
#include "core/sfm/exif.hpp"
#include "core/sfm/import_model.hpp"
#include "core/sfm/model_conversion.hpp"
#include "core/sfm/stage_timer.hpp"

namespace prism3d::sfm {
namespace fs = std::filesystem;

std::vector<fs::path> scene_image_paths(const fs::path& scene) {
  auto paths = io::list_images(scene / "images");
  if (paths.empty()) paths = io::list_images(scene);
  if (paths.empty()) throw Error(scene.string() + ": no PNG/JPEG images in images/ or in the folder itself");
  return paths;
}

InitResult initialize(const fs::path& scene, const InitOptions& options) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  InitResult result;
  switch (options.method) {
    case InitMethod::kBuiltin: {
      const auto paths = scene_image_paths(scene);
      std::vector<io::Image> images;
      std::vector<std::string> names;
      for (const auto& p : paths) {
        images.push_back(io::read_image(p));
        names.push_back(p.filename().string());
      }
      InitOptions o = options;
      if (o.reconstruction.focal_px <= 0) {
        const auto f = focal_from_exif(paths.front(), images.front().width, images.front().height);
        if (f) {
          o.reconstruction.focal_px = *f;
          if (!options.quiet) logf(LogLevel::kInfo, "[init] focal %.1f px from EXIF", *f);
        }
      }
      result = initialize_builtin(images, names, o);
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
