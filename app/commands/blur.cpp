// `prism3d blur PHOTOS --out SCENE`: real-texture blur scenes from real photos
// (core/synth/photo_blur.hpp).
#include <cstdio>

#include "app/commands/commands.hpp"
#include "core/common/error.hpp"
#include "core/synth/photo_blur.hpp"

namespace prism3d::app {

int blur_command(Args& a) {
  const std::string photos = a.positional(0, "PHOTOS");
  const std::string out = a.get_or("out", "");
  if (out.empty()) throw UsageError("--out SCENE is required");
  synth::PhotoBlurOptions o;
  o.length_px = a.get_double("length", o.length_px);
  o.bend = a.get_double("bend", o.bend);
  o.seed = static_cast<unsigned>(a.get_int("seed", int(o.seed)));
  o.jpeg_quality = a.get_int("jpeg-quality", o.jpeg_quality);
  if (o.jpeg_quality < 1 || o.jpeg_quality > 100) throw UsageError("--jpeg-quality: expected 1..100");
  o.quiet = a.flag("quiet");
  a.finish();
  const synth::PhotoBlurResult r = synth::blur_photo_folder(photos, out, o);
  if (!o.quiet)
    std::printf("blur: %d photos blurred along %.0f px paths into %s\n", r.photos, o.length_px, out.c_str());
  return 0;
}

std::string blur_usage() {
  return "usage: prism3d blur PHOTOS --out SCENE [--length PX] [--bend F] [--seed S]\n"
         "         [--jpeg-quality Q]\n"
         "  Blurs each photo of PHOTOS (PNG/JPEG, name order, one at a time) along its own\n"
         "  camera-shake path: a quadratic Bezier PX long (30) in a random direction, its\n"
         "  middle pushed sideways by up to F x its length (0.4), convolved in linear light.\n"
         "  Writes SCENE/images/ (JPEGs keep the original's EXIF; quality Q, 95),\n"
         "  SCENE/gt/sharp/ (the originals) and SCENE/gt/blur_kernels.txt (each path), so\n"
         "  `train SCENE` scores its deblurred images against the sharp photos. PX is in\n"
         "  the photos' own pixels: 120 on a 2832 px photo is 30 px at the init's 708 px.";
}

}  // namespace prism3d::app
