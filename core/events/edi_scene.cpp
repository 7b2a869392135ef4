#include "core/events/edi_scene.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "core/common/log.hpp"
#include "core/common/progress.hpp"
#include "core/events/edi_report.hpp"
#include "core/io/image.hpp"

namespace prism3d::events {
namespace fs = std::filesystem;

std::filesystem::path temporary_edi_folder() {
  static std::atomic<int> counter{0};
  const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
  return fs::temp_directory_path() /
         ("prism3d_edi_" + std::to_string(::getpid()) + "_" + std::to_string(stamp) + "_" + std::to_string(counter++));
}

EdiSceneCopy write_edi_scene(const fs::path& scene, const fs::path& work, const EdiOptions& options, bool quiet) {
  EdiOptions opt = options;
  std::unique_ptr<Progress> progress;
  opt.progress = [&](int done, int total, const std::string& name) {
    if (!progress) progress = std::make_unique<Progress>("edi", total, quiet);
    progress->update(done, name);
  };
  const EdiResult result = deblur_scene_with_events(scene, opt);
  if (progress) progress->finish();
  fs::create_directories(work / "images");
  for (const auto& img : result.images) io::write_image(work / "images" / img.name, img.image);
  const EdiReport rep = write_edi_report(scene, work, result, options, work / "edi.json");
  EdiSceneCopy out;
  out.folder = work;
  out.images = static_cast<int>(result.images.size());
  out.median_c = rep.median_c;
  if (!quiet) {
    char line[512];
    int n = std::snprintf(line, sizeof line, "edi: %d pseudo-sharp images -> %s, median c %.3f", out.images,
                          (work / "images").string().c_str(), out.median_c);
    if (rep.n_gt && n > 0 && n < static_cast<int>(sizeof line))
      std::snprintf(line + n, sizeof line - n, ", PSNR %.2f dB (blurry %.2f)", rep.mean_psnr, rep.mean_input_psnr);
    log_line(LogLevel::kInfo, line);
  }
  return out;
}

}  // namespace prism3d::events
