// `prism3d init`: robust initialization of a scene folder into a COLMAP binary model.
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app/commands/commands.hpp"
#include "app/commands/event_init.hpp"
#include "core/common/error.hpp"
#include "core/io/colmap_model.hpp"
#include "core/sfm/initialize.hpp"

namespace {

using namespace prism3d;

std::vector<int> parse_offsets(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      const int v = std::stoi(item);
      if (v <= 0) throw std::invalid_argument("non-positive");
      out.push_back(v);
    } catch (const std::exception&) {
      throw app::UsageError("--offsets: expected positive integers separated by commas, got '" + s + "'");
    }
  }
  return out;
}

int run_init(app::Args& a) {
  const std::filesystem::path scene = a.positional(0, "SCENE");
  const auto out = a.get("out");
  sfm::InitOptions o;
  o.method = sfm::parse_init_method(a.get_or("method", "builtin"));
  if (const auto m = a.get("model")) o.import_model = *m;
  const std::string graph = a.get_or("view-graph", "sequential");
  if (graph == "sequential")
    o.view_graph = sfm::ViewGraphMode::kSequential;
  else if (graph == "unordered")
    o.view_graph = sfm::ViewGraphMode::kUnordered;
  else
    throw app::UsageError("--view-graph: expected sequential or unordered, got '" + graph + "'");
  if (const auto s = a.get("offsets")) o.sequence_offsets = parse_offsets(*s);
  o.max_side = a.get_int("max-side", o.max_side);
  o.fallback_resolutions = a.get_int("resolution-retries", o.fallback_resolutions);
  o.query_frames = a.get_int("query-frames", o.query_frames);
  o.grid_spacing = a.get_int("grid", o.grid_spacing);
  o.fb_threshold_px = a.get_double("fb-threshold", o.fb_threshold_px);
  o.dis_preset = a.get_int("dis-preset", o.dis_preset);
  o.focal_px = a.get_double("focal", 0);
  const std::string cam = a.get_or("camera", "pinhole");
  if (cam == "pinhole")
    o.camera_model = math::CameraModel::kPinhole;
  else if (cam == "simple_radial")
    o.camera_model = math::CameraModel::kSimpleRadial;
  else
    throw app::UsageError("--camera: expected pinhole or simple_radial, got '" + cam + "'");
  o.refine_focal = !a.flag("fix-focal");
  o.fine_flow_refit = !a.flag("no-fine-refit");
  o.feature_tracks = !a.flag("no-features");
  o.feature_weight = a.get_double("feature-weight", o.feature_weight);
  o.presmooth_px = a.get_double("presmooth", o.presmooth_px);
  o.heavy_presmooth_px = a.get_double("heavy-presmooth", o.heavy_presmooth_px);
  o.heavy_blur_error_px = a.get_double("heavy-blur-error", o.heavy_blur_error_px);
  o.heavy_pass = sfm::parse_heavy_pass(a.get_or("heavy-pass", "paths"));
  o.estimate_blur_paths = a.flag("estimate-blur-paths");
  if (const auto c = a.get("colmap")) o.colmap_binary = *c;
  o.colmap_sequential = a.flag("sequential-matcher");
  o.keep_workspace = a.flag("keep-workspace");
  o.threads = a.get_int("threads", o.threads);
  o.quiet = a.flag("quiet");
  a.flag("verbose");
  const bool text = a.flag("text");
  const bool use_events = a.flag("events");
  const events::EdiOptions edi = app::parse_edi_options(a);
  const auto edi_dir = a.get("edi-dir");
  a.finish();
  if (!out) throw app::UsageError("--out SPARSE is required");
  if (o.max_side < 32) throw app::UsageError("--max-side must be at least 32");
  if (o.fallback_resolutions < 0) throw app::UsageError("--resolution-retries must be >= 0");
  if (o.grid_spacing < 2) throw app::UsageError("--grid must be at least 2");

  sfm::InitResult r;
  if (use_events) {
    // PRISM3D-E: the initializer sees the EDI pseudo-sharp images (a scene copy next to the model,
    // never inside the user's scene); the model names the same images as SCENE/images.
    const std::filesystem::path work = edi_dir ? std::filesystem::path(*edi_dir) : std::filesystem::path(*out) / "edi";
    r = app::initialize_from_events(scene, work, o, edi).init;
  } else {
    r = sfm::initialize(scene, o);
  }
  if (text)
    io::write_colmap_model_text(r.model, *out);
  else
    io::write_colmap_model_binary(r.model, *out);
  std::printf(
      "{\"scene\": \"%s\", \"method\": \"%s\", \"registered\": %d, \"images\": %d, \"points\": %zu, "
      "\"mean_reprojection_error_px\": %.4f, \"focal_px\": %.2f, \"working_side_px\": %d, \"presmooth_px\": %.2f, "
      "\"fine_refit\": %s, \"feature_tracks\": %d, \"seconds\": %.2f, \"out\": \"%s\"}\n",
      scene.string().c_str(), r.stats.method.c_str(), r.stats.registered_images, r.stats.total_images, r.stats.points,
      r.stats.mean_reprojection_error_px, r.stats.focal_px, r.stats.working_side_px,
      r.stats.presmooth_px, r.stats.fine_refit ? "true" : "false", r.stats.feature_tracks, r.stats.seconds,
      out->c_str());
  return r.stats.registered_images >= 2 ? 0 : 1;
}

}  // namespace

namespace prism3d::app {

int init_command(Args& a) { return run_init(a); }
std::string init_usage() {
  return "usage: prism3d init SCENE --out SPARSE [--method builtin|colmap|import] [options]\n"
         "  Writes a COLMAP binary model (cameras/images/points3D.bin) to SPARSE (created).\n"
         "  --method builtin   dense-flow SfM that tolerates heavy blur (default)\n"
         "           colmap    COLMAP 3.8 CLI on CPU (feature_extractor, matcher, mapper)\n"
         "           import    a VGGSfM/COLMAP model (--model DIR, else SCENE/sparse[/0]),\n"
         "                     intrinsics rescaled to the image size\n"
         "builtin options:\n"
         "  --view-graph sequential|unordered  name-order sequence (default) or photo set\n"
         "  --offsets 1,2,3     sequence pairs (k, k+d)\n"
         "  --max-side 640      working resolution (px)\n"
         "  --resolution-retries 2  while views stay unregistered, again at 3/4 the working\n"
         "                      side (kept only if it registers more views); 0: never\n"
         "  --no-fine-refit     keep the model of half-resolution flow (by default it is refit\n"
         "                      with full-resolution flow tracks, kept when they fit better)\n"
         "  --no-features       flow tracks only (by default SIFT tracks, matched on the pairs\n"
         "                      the flow trusts, are added)\n"
         "  --feature-weight 3  weight of a SIFT observation (x a flow observation's)\n"
         "  --presmooth 1       Gaussian sigma (px at working resolution) of the grey images flow\n"
         "                      and SIFT see; 0: none\n"
         "  --heavy-blur-error 0.5  when the first model's mean reprojection error (working px)\n"
         "                      exceeds this (heavy blur), the reconstruction runs again, kept\n"
         "                      if it registers as many views: with --heavy-pass paths\n"
         "                      (default) on flow between pairs blurred along each other's\n"
         "                      estimated blur path; with --heavy-pass presmooth on images\n"
         "                      low-passed by --heavy-presmooth 3 (0: no heavy pass at all)\n"
         "  --estimate-blur-paths  blur-equalised flow from the first pass on (by default only\n"
         "                      the heavy pass uses it; worse at light blur, docs/results.md)\n"
         "  --grid 10           query grid spacing (px at working resolution)\n"
         "  --query-frames 0 (every frame)  --fb-threshold 1.0 (px)   --dis-preset 0|1|2\n"
         "  --focal F           focal length in px (default: EXIF, else searched on the best pairs)\n"
         "  --fix-focal         do not refine the focal length\n"
         "  --camera pinhole|simple_radial\n"
         "colmap options: --colmap PATH (default /usr/bin/colmap) --sequential-matcher --keep-workspace\n"
         "events (PRISM3D-E):\n"
         "  --events            initialize from EDI pseudo-sharp images of events/ (written to\n"
         "                      --edi-dir, default SPARSE/edi) instead of the blurry images\n"
         + app::edi_options_help() +
         "common: --text (write text instead of binary) --threads N --quiet";
}

}  // namespace prism3d::app
