// `prism3d demo`: the embedded default job. Synthesises a small motion-blurred scene, trains
// PRISM3D on it, writes a run folder and prints what deblurring gained.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>

#include "app/command.hpp"
#include "app/commands/commands.hpp"
#include "app/commands/init_options.hpp"
#include "app/commands/train_options.hpp"
#include "core/common/error.hpp"
#include "core/io/json.hpp"
#include "core/synth/generator.hpp"

namespace prism3d::app {
namespace {
namespace fs = std::filesystem;

void print_metrics(const fs::path& run) {
  io::Json m = io::read_json_file(run / "metrics.json");
  auto num = [&](const char* group, const char* key) -> double {
    const io::Json* g = m.find(group);
    const io::Json* v = g ? g->find(key) : nullptr;
    return v && v->is_number() ? v->as_number() : NAN;
  };
  const io::Json* cfg = m.find("config");
  std::printf("\nPRISM3D demo results (%s, init %s)\n", run.string().c_str(),
              cfg ? cfg->string_or("init", "?").c_str() : "?");
  std::printf("  deblurring  : PSNR %.2f dB (blurry input %.2f dB), SSIM %.3f (input %.3f)\n", num("deblur", "psnr"),
              num("deblur", "input_psnr"), num("deblur", "ssim"), num("deblur", "input_ssim"));
  std::printf("  novel views : PSNR %.2f dB, after test-pose refinement %.2f dB\n", num("novel", "psnr"),
              num("novel", "psnr_pose_refined"));
  std::printf("  poses       : relative APE %.4f, rotation error %.3f deg\n", num("poses", "ape_rmse_rel"),
              num("poses", "rot_err_deg"));
  std::printf("  time        : %.1f s, %d Gaussians\n", m.number_or("seconds", NAN),
              static_cast<int>(m.number_or("gaussians", 0)));
  std::printf("  outputs     : %s/{point_cloud.ply, deblurred/, novel/, trajectories.tum, metrics.json}\n",
              run.string().c_str());
}

int demo_main(Args& a) {
  const fs::path out = a.get_or("out", "out/demo");
  const bool quiet = a.flag("quiet");
  const bool headless = a.flag("headless");
  a.flag("verbose");
  synth::SynthOptions so;
  so.out = out / "scene";
  so.preset = a.get_or("preset", "room");
  so.views = a.get_int("views", 12);
  so.subframes = 9;
  so.levels = {a.get_int("level", 9)};
  so.test_views = 3;
  so.width = 240;
  so.height = 180;
  so.seed = static_cast<std::uint64_t>(a.get_int("seed", 1));
  so.points = 3000;
  // The demo stays a mild, quick case (the benchmark default shakes 2.5x harder).
  so.shake_rot_deg = 2.0;
  so.shake_trans = 0.04;
  if (!quiet) so.progress = [](const std::string& line) { std::fprintf(stderr, "synth: %s\n", line.c_str()); };

  train::TrainConfig tc;
  tc.iterations = 3000;
  tc.downsample = 1;
  tc.checkpoint_every = 500;
  tc.cap_max = 30000;
  tc.nvs_pose_steps = 100;
  // Oracle initialisation (gt/sparse poses + points, the paper's "*" rows): the builtin dense-flow
  // SfM does not yet register this small, strongly blurred scene reliably (see the README), and
  // a wrong start would hide what the blur model does. `--init builtin` runs it anyway.
  tc.init = train::InitSource::kGtOracle;
  // PRISM3D-E: the scene gets events, and the initialisation runs on their EDI images (the
  // oracle's poses would not need them).
  if (a.flag("events")) so.events = true, tc.init = train::InitSource::kBuiltin;
  tc = parse_train_options(a, tc);
  add_training_init_options(a, tc, quiet);
  a.finish();

  if (!quiet)
    std::fprintf(stderr, "demo: synthesising a blurred '%s' scene into %s\n", so.preset.c_str(),
                 so.out.string().c_str());
  auto reports = synth::generate(so);
  if (reports.empty() || reports[0].folders.empty()) throw Error("demo: synth produced no scene");
  tc.scene = reports[0].folders[0].string();
  tc.out = (out / "run").string();
  if (!quiet) std::fprintf(stderr, "demo: training on %s -> %s\n", tc.scene.c_str(), tc.out.c_str());
  run_training(tc, quiet);
  print_metrics(tc.out);
  // With a display and a studio build, open the finished run in the studio.
  const bool have_view = find_command("view") != nullptr;
  if (!headless && std::getenv("DISPLAY") && have_view) {
    std::fprintf(stderr, "demo: opening the studio (close the window to finish)\n");
    const std::string cmd = "\"" + fs::read_symlink("/proc/self/exe").string() + "\" view \"" + tc.out + "\"";
    return std::system(cmd.c_str()) == 0 ? 0 : 1;
  }
  return 0;
}

}  // namespace

int demo_command(Args& a) { return demo_main(a); }
std::string demo_usage() {
  return "usage: prism3d demo [--out DIR] [--headless] [--preset room|object|forward] [--level L]\n"
         "                    [--views N] [--seed S] [train and init options, e.g. --iters N]\n"
         "  --events: the scene gets events and training initialises from their EDI images\n"
         "  (--init builtin unless given).\n"
         "Needs an X display for scene synthesis (VTK): scripts/demo.sh uses xvfb-run when there is none.";
}

}  // namespace prism3d::app
