#pragma once
// The per-view scores of a finished run (RUN/metrics.json "deblur_per_image": the deblurred
// render of each training view against its sharp ground truth), for the Images panel.
#include <filesystem>
#include <map>
#include <string>

namespace prism3d::ui {

struct ViewScore {
  double psnr = 0, ssim = 0;
};

// By image name; empty when the file or the key is absent. Throws prism3d::Error naming the file
// when it is not valid JSON or an entry is malformed.
std::map<std::string, ViewScore> read_view_scores(const std::filesystem::path& metrics_json);

}  // namespace prism3d::ui
