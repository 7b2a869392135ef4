#pragma once
// Reads back every file of a run folder with the reader of its kind, for the tests that kill runs
// or fill their disk: a torn or unreadable file is a test failure.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"
#include "core/io/json.hpp"
#include "core/io/ply.hpp"
#include "core/train/checkpoint.hpp"
#include "tests/reliability/reliability_util.hpp"

namespace prism3d::reliability {

// Parses every file of RUN with the reader of its kind; returns the checkpoint's iteration (-1
// when there is none yet) and counts leftover temporary files (hidden, never read by anyone).
struct FolderCheck {
  std::int64_t checkpoint_iteration = -1;
  int temp_files = 0;
  int files = 0;
};

inline FolderCheck check_run_folder(const fs::path& run) {
  FolderCheck fc;
  if (!fs::exists(run)) return fc;  // killed before it created the folder
  for (const auto& e : fs::recursive_directory_iterator(run)) {
    if (!e.is_regular_file()) continue;
    const fs::path p = e.path();
    const std::string name = p.filename().string();
    SCOPED_TRACE(p.string());
    if (name[0] == '.' && name.find(".tmp.") != std::string::npos) {
      ++fc.temp_files;
      continue;
    }
    ++fc.files;
    const std::string ext = p.extension().string();
    try {
      if (ext == ".p3d") {
        const auto a = train::read_checkpoint(p);
        fc.checkpoint_iteration = a.get_i64("state").at(0);
      } else if (ext == ".json") {
        io::read_json_file(p);
      } else if (ext == ".ply") {
        EXPECT_GT(io::read_gaussian_ply(p).gaussians.size(), 0u);
      } else if (ext == ".png" || ext == ".jpg") {
        io::read_image(p);
      } else if (ext == ".bin" && name == "cameras.bin") {
        io::read_colmap_model(p.parent_path());
      } else if (name == "log.csv") {
        std::istringstream in(read_text(p));
        std::string line;
        std::getline(in, line);
        EXPECT_EQ(line, "iteration,loss,psnr_blur,gaussians,seconds");
        while (std::getline(in, line)) EXPECT_EQ(std::count(line.begin(), line.end(), ','), 4) << line;
      } else if (ext == ".tum") {
        EXPECT_FALSE(read_text(p).empty());
      }
    } catch (const std::exception& ex) {
      ADD_FAILURE() << "torn or unreadable: " << ex.what();
    }
  }
  return fc;
}

}  // namespace prism3d::reliability
