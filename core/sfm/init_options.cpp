#include "core/sfm/init_options.hpp"

#include <algorithm>
#include <sstream>
#include <thread>

#include "core/common/error.hpp"

namespace prism3d::sfm {
namespace {

// One bad field: "init option flow.grid_spacing: must be >= 2, got 1".
[[noreturn]] void bad(const std::string& field, const std::string& rule, double got) {
  std::ostringstream s;
  s << "init option " << field << ": must be " << rule << ", got " << got;
  throw Error(s.str());
}

void at_least(const std::string& field, double value, double min) {
  if (value >= min) return;
  std::ostringstream rule;
  rule << ">= " << min;
  bad(field, rule.str(), value);
}

void positive(const std::string& field, double value) {
  if (!(value > 0)) bad(field, "> 0", value);
}

}  // namespace

InitMethod parse_init_method(const std::string& name) {
  if (name == "builtin") return InitMethod::kBuiltin;
  if (name == "colmap") return InitMethod::kColmap;
  if (name == "import") return InitMethod::kImport;
  throw Error("--method: expected builtin, colmap or import, got '" + name + "'");
}

const char* to_string(InitMethod method) {
  switch (method) {
    case InitMethod::kBuiltin: return "builtin";
    case InitMethod::kColmap: return "colmap";
    case InitMethod::kImport: return "import";
  }
  return "?";
}

HeavyPass parse_heavy_pass(const std::string& name) {
  if (name == "paths") return HeavyPass::kBlurPaths;
  if (name == "presmooth") return HeavyPass::kPresmooth;
  throw Error("--heavy-pass: expected paths or presmooth, got '" + name + "'");
}

const char* to_string(HeavyPass pass) { return pass == HeavyPass::kBlurPaths ? "paths" : "presmooth"; }

ViewGraphMode parse_view_graph_mode(const std::string& name) {
  if (name == "sequential") return ViewGraphMode::kSequential;
  if (name == "unordered") return ViewGraphMode::kUnordered;
  throw Error("--view-graph: expected sequential or unordered, got '" + name + "'");
}

const char* to_string(ViewGraphMode mode) { return mode == ViewGraphMode::kSequential ? "sequential" : "unordered"; }

math::CameraModel parse_init_camera_model(const std::string& name) {
  if (name == "pinhole") return math::CameraModel::kPinhole;
  if (name == "simple_radial") return math::CameraModel::kSimpleRadial;
  throw Error("--camera: expected pinhole or simple_radial, got '" + name + "'");
}

const char* init_camera_model_name(math::CameraModel model) {
  return model == math::CameraModel::kSimpleRadial ? "simple_radial" : "pinhole";
}

void InitOptions::ViewGraphOptions::Check() const {
  for (int d : sequence_offsets) at_least("view_graph.sequence_offsets", d, 1);
  at_least("view_graph.sequence_extra_neighbours", sequence_extra_neighbours, 0);
  if (!(min_similarity >= -1 && min_similarity <= 1)) bad("view_graph.min_similarity", "in [-1, 1]", min_similarity);
  at_least("view_graph.unordered_neighbours", unordered_neighbours, 1);
}

void InitOptions::FlowOptions::Check() const {
  at_least("flow.max_side", max_side, 32);
  at_least("flow.presmooth_px", presmooth_px, 0);
  at_least("flow.query_frames", query_frames, 0);
  at_least("flow.grid_spacing", grid_spacing, 2);
  positive("flow.fb_threshold_px", fb_threshold_px);
  if (dis_preset < 0 || dis_preset > 2) bad("flow.dis_preset", "0, 1 or 2", dis_preset);
}

void InitOptions::FeatureTrackOptions::Check() const { positive("features.weight", weight); }

void InitOptions::HeavyBlurOptions::Check() const {
  at_least("heavy_blur.error_px", error_px, 0);
  at_least("heavy_blur.presmooth_px", presmooth_px, 0);
}

void InitOptions::RefitOptions::Check() const { positive("refit.fine_max_error_ratio", fine_max_error_ratio); }

void InitOptions::RetryOptions::Check() const {
  at_least("retries.resolutions", resolutions, 0);
  if (!(side_factor > 0 && side_factor < 1)) bad("retries.side_factor", "in (0, 1)", side_factor);
  at_least("retries.min_side", min_side, 16);
}

void InitOptions::ReconstructionOptions::Check() const {
  at_least("reconstruction.focal_px", focal_px, 0);
  if (camera_model != math::CameraModel::kPinhole && camera_model != math::CameraModel::kSimpleRadial)
    throw Error("init option reconstruction.camera_model: must be pinhole or simple_radial");
  positive("reconstruction.min_tri_angle_deg", min_tri_angle_deg);
}

void InitOptions::ColmapOptions::Check() const {
  if (binary.empty()) throw Error("init option colmap.binary: must name the COLMAP executable");
}

void InitOptions::EventOptions::Check() const {
  at_least("events.edi.bins", edi.bins, 1);
  if (edi.c && !(*edi.c > 0)) bad("events.edi.c", "> 0", *edi.c);
}

void InitOptions::Check() const {
  view_graph.Check();
  flow.Check();
  features.Check();
  heavy_blur.Check();
  refit.Check();
  retries.Check();
  reconstruction.Check();
  colmap.Check();
  events.Check();
  at_least("threads", threads, 0);
}

int init_threads(const InitOptions& options) {
  if (options.threads > 0) return options.threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

std::string describe(const InitOptions& o) {
  std::ostringstream s;
  s << "method=" << to_string(o.method) << " threads=" << init_threads(o)
    << " view_graph.mode=" << to_string(o.view_graph.mode) << " view_graph.sequence_offsets=";
  const auto& offsets = o.view_graph.sequence_offsets;
  for (size_t i = 0; i < offsets.size(); ++i) s << (i ? "," : "") << offsets[i];
  s << " flow.max_side=" << o.flow.max_side << " flow.presmooth_px=" << o.flow.presmooth_px
    << " flow.grid_spacing=" << o.flow.grid_spacing << " flow.query_frames=" << o.flow.query_frames
    << " flow.fb_threshold_px=" << o.flow.fb_threshold_px << " flow.dis_preset=" << o.flow.dis_preset
    << " flow.blur_paths=" << o.flow.blur_paths.size() << " flow.estimate_blur_paths=" << o.flow.estimate_blur_paths
    << " features.enabled=" << o.features.enabled << " features.weight=" << o.features.weight
    << " heavy_blur.pass=" << to_string(o.heavy_blur.pass) << " heavy_blur.error_px=" << o.heavy_blur.error_px
    << " heavy_blur.presmooth_px=" << o.heavy_blur.presmooth_px << " refit.fine_flow=" << o.refit.fine_flow
    << " refit.fine_max_error_ratio=" << o.refit.fine_max_error_ratio
    << " retries.resolutions=" << o.retries.resolutions << " reconstruction.focal_px=" << o.reconstruction.focal_px
    << " reconstruction.refine_focal=" << o.reconstruction.refine_focal
    << " reconstruction.camera_model=" << init_camera_model_name(o.reconstruction.camera_model)
    << " reconstruction.camera_from_exif=" << o.reconstruction.camera_from_exif;
  return s.str();
}

}  // namespace prism3d::sfm
