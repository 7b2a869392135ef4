// `prism3d synth`: the PRISM3D-E-style benchmark generator (blur levels, events, ground truth).
#include <cstdio>
#include <sstream>

#include "app/commands/commands.hpp"
#include "core/common/error.hpp"
#include "core/synth/generator.hpp"

namespace {

void parse_size(const std::string& s, int& w, int& h) {
  const auto x = s.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    size_t u1 = 0, u2 = 0;
    w = std::stoi(s.substr(0, x), &u1);
    h = std::stoi(s.substr(x + 1), &u2);
    if (u1 != x || u2 != s.size() - x - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw prism3d::app::UsageError("option --size expects WxH (e.g. 400x300), got '" + s + "'");
  }
}

const char* kUsage =
    "usage: prism3d synth --out DIR [--preset room|object|forward|all] [--mesh FILE]\n"
    "                     [--views 20] [--subframes 11] [--levels 1,3,5,7,9,11] [--test-views 5]\n"
    "                     [--events [--events-txt]] [--seed S] [--size WxH] [--supersample 2]\n"
    "                     [--shake-trans 0.1] [--shake-rot 5.0] [--exposure 0.1] [--gap 0.1]\n"
    "                     [--points 4000] [--c-pos 0.2] [--c-neg 0.2] [--quiet]\n"
    "Renders each view as a burst of sharp sub-frames along a random smooth 6-DoF shake and\n"
    "writes one scene folder per blur level, DIR/<scene>_L<level>/ (level L = mean of the L\n"
    "central sub-frames in linear light; L = 1 is sharp), with gt/ (sharp frames, COLMAP poses\n"
    "and surface points, sub-frame poses, sharp test views), scene.json and, with --events,\n"
    "ESIM-simulated events. --mesh uses an OBJ/PLY/glTF file instead of a preset.\n"
    "--shake-trans is in metres (scaled per preset; for --mesh, in units of the mesh radius),\n"
    "--shake-rot in degrees over the whole burst (x1.8 on forward). Needs an X display: without one run under\n"
    "xvfb-run -a -s \"-screen 0 1280x800x24\" prism3d synth ...";

}  // namespace

namespace prism3d::app {

int synth_command(Args& a) {
  prism3d::synth::SynthOptions o;
  o.events = a.flag("events");
  o.events_txt = a.flag("events-txt");
  const bool quiet = a.flag("quiet");
  a.flag("verbose");
  const auto out = a.get("out");
  o.preset = a.get_or("preset", "all");
  o.mesh = a.get_or("mesh", "");
  o.views = a.get_int("views", o.views);
  o.subframes = a.get_int("subframes", o.subframes);
  if (auto l = a.get("levels")) o.levels = prism3d::app::parse_int_list("levels", *l, 1);
  o.test_views = a.get_int("test-views", o.test_views);
  o.seed = static_cast<std::uint64_t>(a.get_int("seed", 0));
  if (auto s = a.get("size")) parse_size(*s, o.width, o.height);
  o.supersample = a.get_int("supersample", o.supersample);
  o.shake_trans = a.get_double("shake-trans", o.shake_trans);
  o.shake_rot_deg = a.get_double("shake-rot", o.shake_rot_deg);
  o.exposure_s = a.get_double("exposure", o.exposure_s);
  o.gap_s = a.get_double("gap", o.gap_s);
  o.points = a.get_int("points", o.points);
  o.esim.c_pos = a.get_double("c-pos", o.esim.c_pos);
  o.esim.c_neg = a.get_double("c-neg", o.esim.c_neg);
  a.get("threads");
  a.finish();
  if (!out) throw prism3d::app::UsageError("missing --out DIR");
  o.out = *out;
  if (!quiet) o.progress = [](const std::string& line) { std::fprintf(stderr, "synth %s\n", line.c_str()); };
  const auto reports = prism3d::synth::generate(o);
  for (const auto& r : reports)
    std::printf("%s: %zu level folders in %s, %.1f MB, %.1f s, %d renders, %zu events\n", r.name.c_str(),
                r.folders.size(), o.out.string().c_str(), r.bytes / 1e6, r.seconds, r.renders, r.events);
  return 0;
}

std::string synth_usage() { return kUsage; }

}  // namespace prism3d::app
