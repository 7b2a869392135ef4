// `prism3d synth`: the PRISM3D-E-style benchmark generator (blur levels, events, ground truth).
#include <cstdio>
#include <sstream>

#include "app/commands/commands.hpp"
#include "core/common/error.hpp"
#include "core/common/option_table.hpp"
#include "core/synth/generator.hpp"

namespace prism3d::app {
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
    throw UsageError("option --size expects WxH (e.g. 400x300), got '" + s + "'");
  }
}

// The command line's view of the generator options: --event-c sets both thresholds, which
// --event-c-on / --event-c-off override.
struct SynthFlags {
  synth::SynthOptions o;
  double event_c = 0.2;
  double event_c_on = 0, event_c_off = 0;
};

// A row for a member of the simulated sensor, SynthFlags::o.esim.
template <class M>
Option<SynthFlags> sensor_option(std::string flag, M events::EsimConfig::*m, std::string meta, std::string help) {
  return option_at<SynthFlags, M>(
      std::move(flag), "", [m](SynthFlags& f) -> M& { return f.o.esim.*m; }, std::move(meta), std::move(help));
}

const OptionTable<SynthFlags>& synth_options() {
  using F = SynthFlags;
  using O = synth::SynthOptions;
  using E = events::EsimConfig;
  static const OptionTable<F> rows = {
      option("preset", "", &F::o, &O::preset, "NAME", "room | object | forward | all"),
      option("views", "", &F::o, &O::views, "N", "training views"),
      option("subframes", "", &F::o, &O::subframes, "F", "sharp sub-frames per burst (odd)"),
      option("test-views", "", &F::o, &O::test_views, "N", "sharp test views between the training views"),
      option("seed", "", &F::o, &O::seed, "S", "scene, shake and sensor seed"),
      option("supersample", "", &F::o, &O::supersample, "N", "render at N x the size, box-filtered"),
      option("shake-trans", "", &F::o, &O::shake_trans, "M", "shake translation over the burst (scaled per preset)"),
      option("shake-rot", "", &F::o, &O::shake_rot_deg, "DEG", "shake rotation over the burst"),
      option("exposure", "", &F::o, &O::exposure_s, "S", "time from the first to the last sub-frame"),
      option("gap", "", &F::o, &O::gap_s, "S", "dead time between bursts"),
      option("points", "", &F::o, &O::points, "N", "GT surface points in gt/sparse/points3D.txt"),
      option("events", "", &F::o, &O::events, "", "simulate an event camera (events/events.h5, exposures.txt)"),
      option("events-txt", "", &F::o, &O::events_txt, "", "also write events/events.txt (about 2x the size)"),
      // The sensor (core/events/simulator.hpp; v2e / rpg_esim parameter names in docs/method.md#event-simulator).
      option("event-c", "", &F::event_c, "C", "nominal contrast threshold, ON and OFF (log units)").at_least(0.01),
      option("event-c-on", "", &F::event_c_on, "C", "ON threshold, 0: --event-c").at_least(0),
      option("event-c-off", "", &F::event_c_off, "C", "OFF threshold, 0: --event-c").at_least(0),
      sensor_option("event-mismatch", &E::sigma_mismatch, "SIGMA", "per-pixel threshold deviation (v2e sigma_thres)")
          .at_least(0),
      sensor_option("event-noise", &E::sigma_noise, "SIGMA",
                    "per-event threshold noise (rpg_esim contrast_threshold_sigma)")
          .at_least(0),
      sensor_option("event-refractory", &E::refractory_s, "S", "refractory period (v2e refractory_period_s)")
          .at_least(0),
      sensor_option("event-shot-noise", &E::shot_noise_hz, "HZ",
                    "background activity per pixel, ON+OFF (v2e shot_noise_rate_hz)")
          .at_least(0),
      sensor_option("event-leak", &E::leak_hz, "HZ", "leak events per pixel (v2e leak_rate_hz)").at_least(0),
      sensor_option("event-hot-pixels", &E::hot_pixel_fraction, "FRACTION",
                    "fraction of hot pixels (leaking at --event-hot-rate)")
          .within(0, 1),
      sensor_option("event-hot-rate", &E::hot_pixel_hz, "HZ", "a hot pixel's leak rate").at_least(0),
  };
  return rows;
}

}  // namespace

int synth_command(Args& a) {
  SynthFlags f;
  read_options(a, synth_options(), f);
  synth::SynthOptions& o = f.o;
  o.esim.c_pos = f.event_c_on > 0 ? f.event_c_on : f.event_c;
  o.esim.c_neg = f.event_c_off > 0 ? f.event_c_off : f.event_c;
  const bool quiet = a.flag("quiet");
  a.flag("verbose");
  const auto out = a.get("out");
  o.mesh = a.get_or("mesh", "");
  if (auto l = a.get("levels")) o.levels = parse_int_list("levels", *l, 1);
  if (auto s = a.get("size")) parse_size(*s, o.width, o.height);
  a.get("threads");
  a.finish();
  if (!out) throw UsageError("missing --out DIR");
  o.out = *out;
  if (!quiet) o.progress = [](const std::string& line) { std::fprintf(stderr, "synth %s\n", line.c_str()); };
  const auto reports = synth::generate(o);
  for (const auto& r : reports)
    std::printf("%s: %zu level folders in %s, %.1f MB, %.1f s, %d renders, %zu events\n", r.name.c_str(),
                r.folders.size(), o.out.string().c_str(), r.bytes / 1e6, r.seconds, r.renders, r.events);
  return 0;
}

std::string synth_usage() {
  const synth::SynthOptions d;
  std::string levels;
  for (int l : d.levels) levels += (levels.empty() ? "" : ",") + std::to_string(l);
  return "usage: prism3d synth --out DIR [options]\n"
         "Renders each view as a burst of sharp sub-frames along a random smooth 6-DoF shake and\n"
         "writes one scene folder per blur level, DIR/<scene>_L<level>/ (level L = mean of the L\n"
         "central sub-frames in linear light; L = 1 is sharp), with gt/ (sharp frames, COLMAP poses\n"
         "and surface points, sub-frame poses, sharp test views), scene.json and, with --events,\n"
         "ESIM-simulated events. --shake-trans is in metres (scaled per preset; for --mesh, in units of\n"
         "the mesh radius), --shake-rot in degrees over the whole burst (x1.8 on forward).\n"
         "  --out DIR             output folder\n"
         "  --mesh FILE           an OBJ/PLY/glTF file instead of a preset\n"
         "  --levels L,L,...      blur levels, odd, <= --subframes (" +
         levels + ")\n  --size WxH            image size (" + std::to_string(d.width) + "x" + std::to_string(d.height) +
         ")\n" + options_help(synth_options(), SynthFlags{}) +
         "  --quiet\n"
         "Needs an X display: without one run under xvfb-run -a -s \"-screen 0 1280x800x24\" prism3d synth ...";
}

}  // namespace prism3d::app
