// EDI scene copies and the event-based initialization (PRISM3D-E) used by init and train.
#include "app/commands/event_init.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "app/commands/edi_report.hpp"
#include "core/common/error.hpp"
#include "core/common/progress.hpp"
#include "core/io/image.hpp"

namespace prism3d::app {
namespace fs = std::filesystem;


events::EdiOptions parse_edi_options(Args& a) {
  events::EdiOptions o;
  const std::string method = a.get_or("edi-method", "exact");
  if (method == "binned")
    o.method = events::EdiMethod::kBinned;
  else if (method != "exact")
    throw UsageError("--edi-method: expected exact or binned, got '" + method + "'");
  o.bins = a.get_int("edi-bins", o.bins);
  if (o.bins < 1) throw UsageError("--edi-bins must be >= 1");
  const std::string c = a.get_or("edi-c", "auto");
  if (c == "scene")
    o.share_c = true;
  else if (c != "auto")
    o.c = parse_positive_option(c, "edi-c", "'auto', 'scene' or ");
  return o;
}

std::string edi_options_help() {
  return "  --edi-method exact|binned  EDI from raw events (default) or from --edi-bins bins (13)\n"
         "  --edi-c auto|scene|C   contrast threshold: estimated per image (default), the scene median of\n"
         "                         the estimates, or fixed\n";
}

EdiSceneCopy write_edi_scene(const fs::path& scene, const fs::path& work, const events::EdiOptions& options,
                             bool quiet) {
  events::EdiOptions opt = options;
  std::unique_ptr<Progress> progress;
  opt.progress = [&](int done, int total, const std::string& name) {
    if (!progress) progress = std::make_unique<Progress>("edi", total, quiet);
    progress->update(done, name);
  };
  const events::EdiResult result = events::deblur_scene_with_events(scene, opt);
  if (progress) progress->finish();
  fs::create_directories(work / "images");
  for (const auto& img : result.images) io::write_image(work / "images" / img.name, img.image);
  const EdiReport rep = write_edi_report(scene, work, result, options, work / "edi.json");
  EdiSceneCopy out;
  out.folder = work;
  out.images = static_cast<int>(result.images.size());
  out.median_c = rep.median_c;
  if (!quiet) {
    std::fprintf(stderr, "edi: %d pseudo-sharp images -> %s, median c %.3f", out.images,
                 (work / "images").string().c_str(), out.median_c);
    if (rep.n_gt)
      std::fprintf(stderr, ", PSNR %.2f dB (blurry %.2f)", rep.mean_psnr, rep.mean_input_psnr);
    std::fprintf(stderr, "\n");
  }
  return out;
}

EventInitResult initialize_from_events(const fs::path& scene, const fs::path& work,
                                       const sfm::InitOptions& init_options, const events::EdiOptions& edi_options) {
  if (init_options.method == sfm::InitMethod::kImport)
    throw Error("--events: an imported model is not computed from images; use --method builtin or colmap");
  EventInitResult r;
  r.edi = write_edi_scene(scene, work, edi_options, init_options.quiet);
  r.init = sfm::initialize(work, init_options);
  return r;
}

}  // namespace prism3d::app
