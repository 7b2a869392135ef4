#include "app/commands/init_options.hpp"

#include <algorithm>
#include <functional>
#include <sstream>
#include <vector>

#include "app/commands/edi_report.hpp"
#include "core/common/error.hpp"

namespace prism3d::app {
namespace {

using sfm::InitOptions;

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// One flag: its name, value placeholder ("" for a boolean flag), help, the field it sets (as
// InitOptions::Check names it), the field's value (for the default), and how it is read.
struct InitFlag {
  const char* name;
  const char* value;
  const char* help;
  const char* field;
  std::function<std::string(const InitOptions&)> show;
  std::function<void(Args&, InitOptions&)> read;
};

// A choice's parser throws prism3d::Error naming the flag; on the command line it is a usage error.
template <typename F>
auto as_usage(F&& parse) {
  try {
    return parse();
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
}

const std::vector<InitFlag>& init_flags() {
  static const std::vector<InitFlag> flags = {
      {"view-graph", "sequential|unordered", "name-order sequence or photo set", "view_graph.mode",
       [](const InitOptions& o) { return std::string(sfm::to_string(o.view_graph.mode)); },
       [](Args& a, InitOptions& o) {
         if (auto v = a.get("view-graph")) o.view_graph.mode = as_usage([&] { return sfm::parse_view_graph_mode(*v); });
       }},
      {"offsets", "D,D,...", "sequence pairs (k, k+d)", "view_graph.sequence_offsets",
       [](const InitOptions& o) {
         std::string s;
         for (int d : o.view_graph.sequence_offsets) s += (s.empty() ? "" : ",") + std::to_string(d);
         return s;
       },
       [](Args& a, InitOptions& o) {
         if (auto v = a.get("offsets")) o.view_graph.sequence_offsets = parse_int_list("offsets", *v, 1);
       }},
      {"max-side", "PX", "working resolution (longest side)", "flow.max_side",
       [](const InitOptions& o) { return number(o.flow.max_side); },
       [](Args& a, InitOptions& o) { o.flow.max_side = a.get_int("max-side", o.flow.max_side); }},
      {"resolution-retries", "N",
       "while views stay unregistered, again at 3/4 the working side (kept only if it registers more views); 0: never",
       "retries.resolutions", [](const InitOptions& o) { return number(o.retries.resolutions); },
       [](Args& a, InitOptions& o) { o.retries.resolutions = a.get_int("resolution-retries", o.retries.resolutions); }},
      {"presmooth", "SIGMA", "Gaussian sigma (working px) of the grey images flow and SIFT see; 0: none",
       "flow.presmooth_px", [](const InitOptions& o) { return number(o.flow.presmooth_px); },
       [](Args& a, InitOptions& o) { o.flow.presmooth_px = a.get_double("presmooth", o.flow.presmooth_px); }},
      {"grid", "PX", "query grid spacing (working px)", "flow.grid_spacing",
       [](const InitOptions& o) { return number(o.flow.grid_spacing); },
       [](Args& a, InitOptions& o) { o.flow.grid_spacing = a.get_int("grid", o.flow.grid_spacing); }},
      {"query-frames", "N", "frames that seed tracks; 0: every frame where none reach yet", "flow.query_frames",
       [](const InitOptions& o) { return number(o.flow.query_frames); },
       [](Args& a, InitOptions& o) { o.flow.query_frames = a.get_int("query-frames", o.flow.query_frames); }},
      {"fb-threshold", "PX", "forward-backward flow consistency (working px)", "flow.fb_threshold_px",
       [](const InitOptions& o) { return number(o.flow.fb_threshold_px); },
       [](Args& a, InitOptions& o) { o.flow.fb_threshold_px = a.get_double("fb-threshold", o.flow.fb_threshold_px); }},
      {"dis-preset", "0|1|2", "DIS flow: ultrafast, fast, medium", "flow.dis_preset",
       [](const InitOptions& o) { return number(o.flow.dis_preset); },
       [](Args& a, InitOptions& o) { o.flow.dis_preset = a.get_int("dis-preset", o.flow.dis_preset); }},
      {"estimate-blur-paths", "",
       "blur-equalised flow from the first pass on (by default only the heavy pass uses it; worse at light blur)",
       "flow.estimate_blur_paths", nullptr,
       [](Args& a, InitOptions& o) {
         o.flow.estimate_blur_paths = a.flag("estimate-blur-paths") || o.flow.estimate_blur_paths;
       }},
      {"no-features", "", "flow tracks only (by default SIFT tracks, matched on the pairs the flow trusts, are added)",
       "features.enabled", nullptr,
       [](Args& a, InitOptions& o) { o.features.enabled = !a.flag("no-features") && o.features.enabled; }},
      {"feature-weight", "W", "weight of a SIFT observation (x a flow observation's)", "features.weight",
       [](const InitOptions& o) { return number(o.features.weight); },
       [](Args& a, InitOptions& o) { o.features.weight = a.get_double("feature-weight", o.features.weight); }},
      {"heavy-blur-error", "PX",
       "when the first model's mean reprojection error (working px) exceeds this (heavy blur), the reconstruction "
       "runs again, kept if it registers as many views",
       "heavy_blur.error_px", [](const InitOptions& o) { return number(o.heavy_blur.error_px); },
       [](Args& a, InitOptions& o) {
         o.heavy_blur.error_px = a.get_double("heavy-blur-error", o.heavy_blur.error_px);
       }},
      {"heavy-pass", "paths|presmooth",
       "that pass: flow between pairs blurred along each other's estimated blur path, or images low-passed by "
       "--heavy-presmooth",
       "heavy_blur.pass", [](const InitOptions& o) { return std::string(sfm::to_string(o.heavy_blur.pass)); },
       [](Args& a, InitOptions& o) {
         if (auto v = a.get("heavy-pass")) o.heavy_blur.pass = as_usage([&] { return sfm::parse_heavy_pass(*v); });
       }},
      {"heavy-presmooth", "SIGMA", "the presmooth pass's sigma (working px); 0: no heavy pass at all",
       "heavy_blur.presmooth_px", [](const InitOptions& o) { return number(o.heavy_blur.presmooth_px); },
       [](Args& a, InitOptions& o) {
         o.heavy_blur.presmooth_px = a.get_double("heavy-presmooth", o.heavy_blur.presmooth_px);
       }},
      {"no-fine-refit", "",
       "keep the model of half-resolution flow (by default it is refit with full-resolution flow tracks, kept when "
       "they fit better)",
       "refit.fine_flow", nullptr,
       [](Args& a, InitOptions& o) { o.refit.fine_flow = !a.flag("no-fine-refit") && o.refit.fine_flow; }},
      {"focal", "PX", "focal length at full resolution; 0: EXIF, else searched on the best pairs",
       "reconstruction.focal_px", [](const InitOptions& o) { return number(o.reconstruction.focal_px); },
       [](Args& a, InitOptions& o) { o.reconstruction.focal_px = a.get_double("focal", o.reconstruction.focal_px); }},
      {"fix-focal", "", "do not refine the focal length", "reconstruction.refine_focal", nullptr,
       [](Args& a, InitOptions& o) {
         o.reconstruction.refine_focal = !a.flag("fix-focal") && o.reconstruction.refine_focal;
       }},
      {"camera", "auto|pinhole|simple_radial",
       "camera model; auto: simple_radial for photos whose EXIF names a camera, else pinhole",
       "reconstruction.camera_model",
       [](const InitOptions& o) {
         return o.reconstruction.camera_from_exif
                    ? std::string("auto")
                    : std::string(sfm::init_camera_model_name(o.reconstruction.camera_model));
       },
       [](Args& a, InitOptions& o) {
         const auto v = a.get("camera");
         if (!v) return;
         o.reconstruction.camera_from_exif = *v == "auto";
         if (*v != "auto") o.reconstruction.camera_model = as_usage([&] { return sfm::parse_init_camera_model(*v); });
       }},
      {"colmap", "PATH", "the COLMAP 3.8 executable (method colmap)", "colmap.binary",
       [](const InitOptions& o) { return o.colmap.binary.string(); },
       [](Args& a, InitOptions& o) {
         if (auto v = a.get("colmap")) o.colmap.binary = *v;
       }},
      {"sequential-matcher", "", "COLMAP's sequential_matcher instead of exhaustive_matcher",
       "colmap.sequential_matcher", nullptr,
       [](Args& a, InitOptions& o) {
         o.colmap.sequential_matcher = a.flag("sequential-matcher") || o.colmap.sequential_matcher;
       }},
      {"keep-workspace", "", "keep COLMAP's temporary workspace", "colmap.keep_workspace", nullptr,
       [](Args& a, InitOptions& o) { o.colmap.keep_workspace = a.flag("keep-workspace") || o.colmap.keep_workspace; }},
      {"threads", "N", "threads (0: all cores; the builtin model is the same for any count)", "threads",
       [](const InitOptions& o) { return number(o.threads); },
       [](Args& a, InitOptions& o) { o.threads = a.get_int("threads", o.threads); }},
  };
  return flags;
}

// Check() names a field ("init option flow.max_side: ..."); the user typed a flag.
void check_as_usage(const InitOptions& o) {
  try {
    o.Check();
  } catch (const Error& e) {
    std::string msg = e.what();
    for (const InitFlag& f : init_flags()) {
      const std::string field = std::string("init option ") + f.field + ":";
      if (msg.rfind(field, 0) == 0) msg = std::string("--") + f.name + msg.substr(field.size() - 1);
    }
    throw UsageError(msg);
  }
}

}  // namespace

void add_init_options(Args& a, InitOptions& options) {
  for (const InitFlag& f : init_flags()) f.read(a, options);
  check_as_usage(options);
}

std::string init_options_help(bool with_threads) {
  constexpr size_t kIndent = 30, kWidth = 100;
  const InitOptions defaults;
  std::string out;
  for (const InitFlag& f : init_flags()) {
    if (!with_threads && std::string(f.name) == "threads") continue;
    std::string line = std::string("  --") + f.name + (*f.value ? std::string(" ") + f.value : "");
    line += line.size() < kIndent ? std::string(kIndent - line.size(), ' ') : "\n" + std::string(kIndent, ' ');
    std::string text = f.help;
    if (f.show) text += " (" + f.show(defaults) + ")";
    // Word-wrapped under the column where the help starts.
    const size_t nl = line.rfind('\n');
    size_t col = nl == std::string::npos ? line.size() : line.size() - nl - 1;
    std::istringstream words(text);
    for (std::string w; words >> w;) {
      if (col > kIndent && col + 1 + w.size() > kWidth) line += "\n" + std::string(kIndent, ' '), col = kIndent;
      if (col > kIndent) line += ' ', ++col;
      line += w, col += w.size();
    }
    out += line + "\n";
  }
  return out;
}

void add_edi_options(Args& a, InitOptions& options) {
  events::EdiOptions& o = options.events.edi;
  o.method = a.get_choice("edi-method", o.method);
  o.bins = a.get_int("edi-bins", o.bins);
  if (o.bins < 1) throw UsageError("--edi-bins must be >= 1");
  const std::string c = a.get_or("edi-c", "auto");
  if (c == "scene")
    o.share_c = true;
  else if (c != "auto")
    o.c = parse_positive_option(c, "edi-c", "'auto', 'scene' or ");
}

std::string edi_options_help() {
  const events::EdiOptions d;
  return "  --edi-method exact|binned  EDI from raw events (default) or from --edi-bins bins (" +
         std::to_string(d.bins) +
         ")\n"
         "  --edi-c auto|scene|C   contrast threshold: estimated per image (default), the scene median of\n"
         "                         the estimates, or fixed\n";
}

void add_training_init_options(Args& a, train::TrainConfig& config, bool quiet) {
  add_init_options(a, config.sfm);
  add_edi_options(a, config.sfm);
  config.sfm.quiet = quiet;
}

}  // namespace prism3d::app
