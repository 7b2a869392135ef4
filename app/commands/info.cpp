// `prism3d info PATH`: a JSON summary of a scene folder, COLMAP model, 3DGS PLY, events file or
// training run, printed to stdout.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "app/commands/commands.hpp"
#include "core/common/error.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/events.hpp"
#include "core/io/json.hpp"
#include "core/io/ply.hpp"
#include "core/io/scene.hpp"

namespace {
namespace fs = std::filesystem;
using prism3d::io::Json;

bool has_ext(const fs::path& p, std::initializer_list<const char*> exts) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* x : exts)
    if (e == x) return true;
  return false;
}

Json model_summary(const prism3d::io::ColmapModel& m, const fs::path& dir) {
  Json j;
  j["type"] = "colmap_model";
  j["path"] = dir.string();
  std::error_code ec;
  j["format"] = fs::exists(dir / "cameras.bin", ec) ? "binary" : "text";
  j["cameras"] = m.cameras.size();
  Json models = Json::array();
  for (const auto& [id, c] : m.cameras) {
    Json cj;
    cj["id"] = id;
    cj["model"] = std::string(prism3d::math::camera_model_info(c.model).name);
    cj["width"] = c.width;
    cj["height"] = c.height;
    Json params = Json::array();
    for (double p : c.params) params.push_back(p);
    cj["params"] = std::move(params);
    models.push_back(std::move(cj));
    if (models.size() >= 16) break;  // keep the output readable for per-image intrinsics
  }
  j["camera_list"] = std::move(models);
  j["images"] = m.images.size();
  j["points"] = m.points.size();
  size_t obs = 0, track = 0;
  for (const auto& [id, im] : m.images)
    for (auto p : im.point3d_ids) obs += p != prism3d::io::kInvalidPoint3DId;
  double err = 0;
  for (const auto& [id, p] : m.points) {
    track += p.track.size();
    err += p.error;
  }
  j["observations"] = obs;
  if (!m.points.empty()) {
    j["mean_track_length"] = double(track) / m.points.size();
    // COLMAP's stored per-point error (what model_analyzer reports as mean reprojection error).
    j["mean_reprojection_error"] = err / m.points.size();
  }
  if (!m.images.empty()) j["mean_observations_per_image"] = double(obs) / m.images.size();
  return j;
}

Json events_summary(const prism3d::io::EventStream& e, const fs::path& path) {
  Json j;
  j["type"] = "events";
  j["path"] = path.string();
  j["count"] = e.size();
  if (e.width > 0) j["width"] = e.width;
  if (e.height > 0) j["height"] = e.height;
  if (e.size() > 0) {
    j["t_start"] = e.t.front();
    j["t_end"] = e.t.back();
    j["duration_s"] = e.t.back() - e.t.front();
    size_t pos = 0;
    for (auto p : e.p) pos += p > 0;
    j["positive"] = pos;
    j["negative"] = e.size() - pos;
    j["positive_fraction"] = double(pos) / e.size();
    if (e.width == 0 || e.height == 0) {
      j["max_x"] = *std::max_element(e.x.begin(), e.x.end());
      j["max_y"] = *std::max_element(e.y.begin(), e.y.end());
    }
  }
  return j;
}

Json ply_summary(const fs::path& path) {
  const auto ply = prism3d::io::read_gaussian_ply(path);
  const auto& g = ply.gaussians;
  Json j;
  j["type"] = "ply";
  j["path"] = path.string();
  j["count"] = g.size();
  j["sh_degree"] = ply.sh_degree;
  if (g.size() > 0) {
    double lo[3], hi[3];
    std::fill(lo, lo + 3, std::numeric_limits<double>::infinity());
    std::fill(hi, hi + 3, -std::numeric_limits<double>::infinity());
    double omin = 1, omax = 0, osum = 0, smax = 0;
    for (size_t i = 0; i < g.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], double(g.means[i * 3 + k]));
        hi[k] = std::max(hi[k], double(g.means[i * 3 + k]));
        smax = std::max(smax, std::exp(double(g.log_scales[i * 3 + k])));
      }
      const double o = 1.0 / (1.0 + std::exp(-double(g.opacity_logits[i])));
      omin = std::min(omin, o);
      omax = std::max(omax, o);
      osum += o;
    }
    j["bbox"]["min"] = Json(Json::Array{lo[0], lo[1], lo[2]});
    j["bbox"]["max"] = Json(Json::Array{hi[0], hi[1], hi[2]});
    j["opacity"]["min"] = omin;
    j["opacity"]["max"] = omax;
    j["opacity"]["mean"] = osum / g.size();
    j["max_scale"] = smax;
  }
  return j;
}

Json scene_summary(const fs::path& path) {
  const auto s = prism3d::io::load_scene(path);
  Json j;
  j["type"] = "scene";
  j["path"] = path.string();
  j["images"]["count"] = s.images.size();
  j["images"]["width"] = s.width;
  j["images"]["height"] = s.height;
  const char* src[] = {"none", "colmap", "llff"};
  j["model_source"] = src[static_cast<int>(s.model_source)];
  if (s.model) j["model"] = model_summary(*s.model, s.model_dir.empty() ? path : s.model_dir);
  if (s.events) {
    const auto ev = prism3d::io::read_events(s.events->events_file);
    Json e = events_summary(ev, s.events->events_file);
    if (ev.width == 0) e["sensor_from_images"] = Json(Json::Array{s.width, s.height});
    e["exposures"] = s.events->exposures.size();
    j["events"] = std::move(e);
  }
  if (s.gt) {
    j["gt"]["sharp"] = !s.gt->sharp_dir.empty();
    j["gt"]["sparse"] = !s.gt->model_dir.empty();
    j["gt"]["subframes"] = s.gt->subframes.size();
    j["gt"]["test_images"] = s.gt->test_images.size();
    j["gt"]["test_sparse"] = !s.gt->test_model_dir.empty();
  }
  if (s.llff) {
    j["llff"]["hold"] = s.llff->hold;
    j["llff"]["test_images"] = s.llff->test_images.size();
  }
  if (s.meta) j["scene_json"] = s.meta->raw;
  return j;
}

Json run_summary(const fs::path& path) {
  Json j;
  j["type"] = "run";
  j["path"] = path.string();
  std::error_code ec;
  if (fs::is_regular_file(path / "config.json", ec)) j["config"] = prism3d::io::read_json_file(path / "config.json");
  if (fs::is_regular_file(path / "metrics.json", ec)) j["metrics"] = prism3d::io::read_json_file(path / "metrics.json");
  if (fs::is_regular_file(path / "point_cloud.ply", ec)) j["point_cloud"] = ply_summary(path / "point_cloud.ply");
  return j;
}

Json summarize(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw prism3d::Error(path.string() + ": no such file or directory");
  if (fs::is_directory(path, ec)) {
    if (prism3d::io::is_scene_folder(path)) return scene_summary(path);
    if (prism3d::io::is_colmap_model_dir(path)) return model_summary(prism3d::io::read_colmap_model(path), path);
    if (fs::exists(path / "config.json", ec) || fs::exists(path / "metrics.json", ec)) return run_summary(path);
    if (const fs::path md = prism3d::io::find_colmap_model_dir(path); !md.empty())
      return model_summary(prism3d::io::read_colmap_model(md), md);
    throw prism3d::Error(path.string() + ": not a scene folder (images/), COLMAP model or run folder");
  }
  if (has_ext(path, {".ply"})) return ply_summary(path);
  if (has_ext(path, {".h5", ".hdf5", ".txt"})) return events_summary(prism3d::io::read_events(path), path);
  if (has_ext(path, {".json"})) return prism3d::io::read_json_file(path);
  throw prism3d::Error(path.string() + ": unknown file type (expected .ply, .h5, .txt, .json or a folder)");
}

}  // namespace

namespace prism3d::app {

int info_command(Args& a) {
  const std::string path = a.positional(0, "PATH");
  a.finish();
  const Json j = summarize(path);
  std::printf("%s\n", prism3d::io::dump_json(j, 2).c_str());
  return 0;
}

std::string info_usage() {
  return "usage: prism3d info PATH\n\n"
         "PATH is a scene folder (images/ ...), a COLMAP model folder, a 3DGS .ply, an events\n"
         "file (.h5 / .txt), or a training run folder (config.json, metrics.json).\n"
         "Prints one JSON object to stdout; exit 1 when PATH is missing or unreadable.";
}

}  // namespace prism3d::app
