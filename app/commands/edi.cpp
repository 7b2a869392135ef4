// `prism3d edi SCENE --out DIR`: event-based deblurring (EDI) of every image of a scene into
// pseudo-sharp images, with a per-image contrast-threshold report (and metrics when gt/sharp exists).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/commands/commands.hpp"
#include "app/commands/edi_report.hpp"
#include "core/common/error.hpp"
#include "core/common/progress.hpp"
#include "core/events/edi.hpp"
#include "core/io/image.hpp"

namespace prism3d::app {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "usage: prism3d edi SCENE --out DIR [--bins 13] [--c auto|scene|VALUE] [--exact|--binned] [--display]\n"
    "                         [--c-range 0.05,1] [--energy warp|far|ncc|edges|sparsity|ends] [--quiet]\n"
    "  Deblurs every image of SCENE with its events (events/events.h5|txt + events/exposures.txt)\n"
    "  by the event-based double integral at mid-exposure, and writes DIR/NAME (the names of\n"
    "  images/) plus DIR/edi.json (per image: c, energy, events; PSNR/SSIM when gt/sharp exists).\n"
    "  --exact       integrate each pixel's raw events exactly (default)\n"
    "  --binned      E2NeRF-style: E at the --bins+1 bin boundaries\n"
    "  --c           contrast threshold; 'auto' (default) estimates it per image by a golden-section\n"
    "                search (in log c) of the --energy over --c-range; 'scene' estimates per image\n"
    "                and then uses the median for every image\n"
    "  --energy      warp (default): the latents at the exposure's ends, l + c E, must be shifts of the\n"
    "                mid-exposure latent l (per tile); far: mean |grad L| on pixels whose events are all\n"
    "                far from mid-exposure; ncc: correlation with the event density; edges: §10.3;\n"
    "                sparsity, ends: see docs/method.md#contrast-threshold\n"
    "  --display     apply EDI to the sRGB-encoded values (default: decode to linear light first)\n";

double parse_c(const std::string& v, const std::string& option) {
  return parse_positive_option(v, option, option == "c" ? "'auto', 'scene' or " : "");
}

int edi_main(Args& a) {
  events::EdiOptions opt;
  const bool exact = a.flag("exact"), binned = a.flag("binned");
  const bool quiet = a.flag("quiet");
  opt.srgb = !a.flag("display");
  if (exact && binned) throw UsageError("--exact and --binned exclude each other");
  opt.method = binned ? events::EdiMethod::kBinned : events::EdiMethod::kExact;
  opt.bins = a.get_int("bins", 13);
  if (opt.bins < 1) throw UsageError("--bins must be >= 1");
  const std::string c_arg = a.get_or("c", "auto");
  if (c_arg == "scene")
    opt.share_c = true;
  else if (c_arg != "auto")
    opt.c = parse_c(c_arg, "c");
  opt.energy = a.get_choice("energy", opt.energy);
  if (auto range = a.get("c-range")) {
    const auto comma = range->find(',');
    if (comma == std::string::npos) throw UsageError("--c-range expects LO,HI");
    opt.c_min = parse_c(range->substr(0, comma), "c-range");
    opt.c_max = parse_c(range->substr(comma + 1), "c-range");
    if (!(opt.c_max > opt.c_min)) throw UsageError("--c-range: LO must be below HI");
  }
  const auto out = a.get("out");
  const fs::path scene = a.positional(0, "SCENE");
  a.finish();
  if (!out) throw UsageError("--out DIR is required");
  const fs::path out_dir = *out;

  std::unique_ptr<Progress> progress;
  opt.progress = [&](int done, int total, const std::string& name) {
    if (!progress) progress = std::make_unique<Progress>("edi", total, quiet);
    progress->update(done, name);
  };
  const events::EdiResult result = events::deblur_scene_with_events(scene, opt);
  if (progress) progress->finish();

  fs::create_directories(out_dir);
  for (const auto& img : result.images) io::write_image(out_dir / img.name, img.image);
  const EdiReport rep = write_edi_report(scene, out_dir, result, opt, out_dir / "edi.json");
  if (!quiet) {
    std::fprintf(stderr, "edi: %zu images -> %s", result.images.size(), out_dir.string().c_str());
    if (rep.n_c) std::fprintf(stderr, ", mean c %.3f (median %.3f)", rep.mean_c, rep.median_c);
    if (rep.n_gt)
      std::fprintf(stderr, ", PSNR %.2f dB (input %.2f), SSIM %.4f (input %.4f)", rep.mean_psnr, rep.mean_input_psnr,
                   rep.mean_ssim, rep.mean_input_ssim);
    std::fprintf(stderr, "\n");
  }
  return 0;
}

}  // namespace

int edi_command(Args& a) { return edi_main(a); }
std::string edi_usage() { return kUsage; }

}  // namespace prism3d::app
