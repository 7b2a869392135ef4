#pragma once
// The COLMAP 3.8 command-line pipeline (feature_extractor, exhaustive/sequential matcher, mapper)
// on CPU in a temporary workspace: the baseline the builtin SfM is compared with.
#include <filesystem>
#include <functional>
#include <string>

#include "core/io/colmap_model.hpp"

namespace prism3d::sfm {

struct ColmapRunOptions {
  std::filesystem::path binary = "/usr/bin/colmap";
  bool sequential = false;
  bool keep_workspace = false;
  int threads = 2;
  std::function<void(const std::string&)> log;
};

// True when `binary` names an executable file (an absolute path, or a name found in PATH).
bool colmap_available(const std::filesystem::path& binary);

// Runs COLMAP on image_dir and returns the model with the most registered images. Throws
// prism3d::Error when COLMAP is missing, a step fails (the message quotes its log) or no model
// was reconstructed.
io::ColmapModel run_colmap(const std::filesystem::path& image_dir, const ColmapRunOptions& options);

}  // namespace prism3d::sfm
