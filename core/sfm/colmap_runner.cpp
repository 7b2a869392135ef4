// COLMAP CLI runner.
#include "core/sfm/colmap_runner.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/common/error.hpp"

namespace prism3d::sfm {
namespace fs = std::filesystem;
namespace {

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string tail_of(const fs::path& file, size_t chars) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  return s.size() > chars ? s.substr(s.size() - chars) : s;
}

fs::path make_workspace() {
  std::string templ = (fs::temp_directory_path() / "prism3d-colmap-XXXXXX").string();
  if (!mkdtemp(templ.data())) throw Error("colmap: cannot create a temporary workspace in " + templ);
  return templ;
}

}  // namespace

bool colmap_available(const fs::path& binary) {
  if (binary.has_parent_path()) return access(binary.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && access((fs::path(dir) / binary).c_str(), X_OK) == 0) return true;
  return false;
}

io::ColmapModel run_colmap(const fs::path& image_dir, const ColmapRunOptions& options) {
  if (!colmap_available(options.binary))
    throw Error("colmap: '" + options.binary.string() +
                "' is not installed or not executable (Debian: apt install colmap), or use --method builtin");
  if (!fs::is_directory(image_dir)) throw Error("colmap: image folder " + image_dir.string() + " does not exist");
  const fs::path ws = make_workspace();
  const fs::path db = ws / "database.db", sparse = ws / "sparse", log = ws / "colmap.log";
  fs::create_directories(sparse);
  setenv("QT_QPA_PLATFORM", "offscreen", 1);
  const std::string exe = quote(options.binary.string());
  const std::string threads = std::to_string(std::max(1, options.threads));
  struct Step {
    std::string name, args;
  };
  const std::vector<Step> steps{
      {"feature_extractor",
       "--database_path " + quote(db.string()) + " --image_path " + quote(image_dir.string()) +
           " --ImageReader.single_camera 1 --SiftExtraction.use_gpu 0 --SiftExtraction.num_threads " + threads},
      {options.sequential ? "sequential_matcher" : "exhaustive_matcher",
       "--database_path " + quote(db.string()) + " --SiftMatching.use_gpu 0 --SiftMatching.num_threads " + threads},
      {"mapper", "--database_path " + quote(db.string()) + " --image_path " + quote(image_dir.string()) +
                     " --output_path " + quote(sparse.string()) + " --Mapper.num_threads " + threads},
  };
  for (const auto& step : steps) {
    if (options.log) options.log("colmap " + step.name);
    const std::string cmd = exe + " " + step.name + " " + step.args + " >> " + quote(log.string()) + " 2>&1";
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
      const std::string msg = "colmap " + step.name + " failed (exit " + std::to_string(rc) + "); log " + log.string() +
                              " ends with:\n" + tail_of(log, 1500);
      if (!options.keep_workspace) {
        std::error_code ec;
        fs::remove_all(ws, ec);
      }
      throw Error(msg);
    }
  }
  io::ColmapModel best;
  bool found = false;
  for (const auto& entry : fs::directory_iterator(sparse)) {
    if (!entry.is_directory() || !io::is_colmap_model_dir(entry.path())) continue;
    io::ColmapModel m = io::read_colmap_model(entry.path());
    if (!found || m.images.size() > best.images.size()) {
      best = std::move(m);
      found = true;
    }
  }
  if (!options.keep_workspace) {
    std::error_code ec;
    fs::remove_all(ws, ec);
  } else if (options.log) {
    options.log("colmap workspace kept at " + ws.string());
  }
  if (!found) throw Error("colmap mapper reconstructed no model from " + image_dir.string() + " (too few matches)");
  return best;
}

}  // namespace prism3d::sfm
