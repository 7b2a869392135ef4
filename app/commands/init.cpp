// `prism3d init`: robust initialization of a scene folder into a COLMAP binary model.
#include <cstdio>
#include <filesystem>

#include "app/commands/commands.hpp"
#include "app/commands/init_options.hpp"
#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "core/io/colmap_model.hpp"
#include "core/sfm/initialize.hpp"

namespace {

using namespace prism3d;

int run_init(app::Args& a) {
  const std::filesystem::path scene = a.positional(0, "SCENE");
  const auto out = a.get("out");
  sfm::InitOptions o;
  try {
    o.method = sfm::parse_init_method(a.get_or("method", "builtin"));
  } catch (const Error& e) {
    throw app::UsageError(e.what());
  }
  if (const auto m = a.get("model")) o.import.model = *m;
  app::add_init_options(a, o);
  o.quiet = a.flag("quiet");
  if (a.flag("verbose")) set_log_level(LogLevel::kDebug);  // also the options the SfM runs with
  const bool text = a.flag("text");
  const bool use_events = a.flag("events");
  app::add_edi_options(a, o);
  const auto edi_dir = a.get("edi-dir");
  a.finish();
  if (!out) throw app::UsageError("--out SPARSE is required");

  sfm::InitResult r;
  if (use_events) {
    // PRISM3D-E: the initializer sees the EDI pseudo-sharp images (a scene copy next to the model,
    // never inside the user's scene); the model names the same images as SCENE/images.
    o.events.edi_dir = edi_dir ? std::filesystem::path(*edi_dir) : std::filesystem::path(*out) / "edi";
    r = sfm::initialize_from_events(scene, o);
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
      r.stats.mean_reprojection_error_px, r.stats.focal_px, r.stats.working_side_px, r.stats.presmooth_px,
      r.stats.fine_refit ? "true" : "false", r.stats.feature_tracks, r.stats.seconds, out->c_str());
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
         "  --model DIR        import: the model folder\n"
         "builtin and colmap options (defaults in parentheses):\n" +
         app::init_options_help() +
         "events (PRISM3D-E):\n"
         "  --events            initialize from EDI pseudo-sharp images of events/ (written to\n"
         "                      --edi-dir, default SPARSE/edi) instead of the blurry images\n" +
         app::edi_options_help() + "common: --text (write text instead of binary) --quiet --verbose";
}

}  // namespace prism3d::app
