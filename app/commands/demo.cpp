// `prism3d demo`: the embedded default job, the real pipeline end to end. Synthesises a strongly
// shaken scene (the benchmark shake), initialises it with the builtin SfM from the blurry images
// alone, trains the default method on it, and reports what deblurring gained, with the time of
// each stage; writes RUN/compare.png, RUN/studio.png and RUN/flythrough.mp4.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sys/resource.h>
#include <string>
#include <vector>

#include "app/command.hpp"
#include "app/commands/commands.hpp"
#include "app/commands/demo_compare.hpp"
#include "app/commands/init_options.hpp"
#include "app/commands/render_path.hpp"
#include "app/commands/train_options.hpp"
#include "core/common/error.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/json.hpp"
#include "core/sfm/initialize.hpp"
#include "core/synth/generator.hpp"

namespace prism3d::app {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Wall and process CPU time (all threads) of a stage: on a shared machine the wall time says
// how loaded it was, the CPU time what the stage costs.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Stage {
  std::string name;
  double seconds = 0, cpu = 0;
};

class StageTimer {
 public:
  explicit StageTimer(std::vector<Stage>& stages) : stages_(stages) {}
  void start() { wall_ = Clock::now(), cpu_ = cpu_seconds(); }
  void done(const std::string& name) {
    stages_.push_back({name, std::chrono::duration<double>(Clock::now() - wall_).count(), cpu_seconds() - cpu_});
  }

 private:
  std::vector<Stage>& stages_;
  Clock::time_point wall_;
  double cpu_ = 0;
};

void print_results(const fs::path& run, const std::vector<Stage>& stages) {
  io::Json m = io::read_json_file(run / "metrics.json");
  auto num = [&](const char* group, const char* key) -> double {
    const io::Json* g = m.find(group);
    const io::Json* v = g ? g->find(key) : nullptr;
    return v && v->is_number() ? v->as_number() : NAN;
  };
  const io::Json* cfg = m.find("config");
  const double input = num("deblur", "input_psnr");
  std::printf("\nPRISM3D demo results (%s, init %s, %s / %s, n = %d)\n", run.string().c_str(),
              cfg ? cfg->string_or("init", "?").c_str() : "?", cfg ? cfg->string_or("traj", "?").c_str() : "?",
              cfg ? cfg->string_or("densify", "?").c_str() : "?",
              cfg ? static_cast<int>(cfg->number_or("virtual_views", 0)) : 0);
  std::printf("  deblurring  : PSNR %.2f dB vs %.2f dB for the blurry input (%+.2f dB), SSIM %.3f (input %.3f)\n",
              num("deblur", "psnr"), input, num("deblur", "psnr") - input, num("deblur", "ssim"),
              num("deblur", "input_ssim"));
  std::printf("  novel views : PSNR %.2f dB (%+.2f dB over the blurry input), after test-pose refinement %.2f dB\n",
              num("novel", "psnr"), num("novel", "psnr") - input, num("novel", "psnr_pose_refined"));
  std::printf("  poses       : %d of %d views registered, relative APE %.4f, rotation error %.3f deg\n",
              static_cast<int>(num("poses", "registered")), static_cast<int>(num("poses", "total")),
              num("poses", "ape_rmse_rel"), num("poses", "rot_err_deg"));
  std::printf("  model       : %d Gaussians after %d iterations\n", static_cast<int>(m.number_or("gaussians", 0)),
              static_cast<int>(m.number_or("iterations", 0)));
  double total = 0, cpu = 0;
  std::printf("  time        : wall (CPU) seconds per stage\n               ");
  for (const auto& s : stages) {
    std::printf(" %s %.1f (%.1f),", s.name.c_str(), s.seconds, s.cpu);
    total += s.seconds, cpu += s.cpu;
  }
  std::printf(" total %.1f s (CPU %.1f s)\n", total, cpu);
  std::printf(
      "  outputs     : %s/{compare.png, studio.png, flythrough.mp4, point_cloud.ply, deblurred/, novel/,\n"
      "                trajectories.tum, metrics.json}\n",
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
  so.views = a.get_int("views", 20);
  so.levels = {a.get_int("level", 11)};
  so.test_views = 2;
  const std::string size = a.get_or("size", "160x120");
  if (std::sscanf(size.c_str(), "%dx%d", &so.width, &so.height) != 2 || so.width < 32 || so.height < 32)
    throw UsageError("--size must be WxH (at least 32x32), e.g. 200x150");
  so.seed = static_cast<std::uint64_t>(a.get_int("seed", 1));
  so.points = 3000;
  so.texture_size = 256;
  // The benchmark shake (synth's defaults): at level 9 COLMAP registers next to nothing.
  const int frames = a.get_int("flythrough-frames", 72);
  if (!quiet) so.progress = [](const std::string& line) { std::fprintf(stderr, "synth: %s\n", line.c_str()); };

  train::TrainConfig tc;  // the default method: Bezier, MCMC, n = 15, builtin init
  tc.iterations = 6000;
  tc.downsample = 1;  // the scene is small already
  tc.checkpoint_every = 1000;
  // 24k Gaussians keep the demo inside 5 minutes on 2 cores at +5.7 dB; 30k gain 0.3 dB more
  // but take 40 s longer (docs/benchmarks.md#the-demo).
  tc.cap_max = 24000;
  tc.nvs_pose_steps = 100;
  // PRISM3D-E: the scene gets events, and the initialisation runs on their EDI images.
  if (a.flag("events")) so.events = true;
  tc.events = so.events;
  tc = parse_train_options(a, tc);
  add_training_init_options(a, tc, quiet);
  a.finish();

  std::vector<Stage> stages;
  StageTimer timer(stages);
  if (!quiet)
    std::fprintf(stderr, "demo: synthesising a blurred '%s' scene (level %d, %d views, %dx%d) into %s\n",
                 so.preset.c_str(), so.levels[0], so.views, so.width, so.height, so.out.string().c_str());
  timer.start();
  auto reports = synth::generate(so);
  if (reports.empty() || reports[0].folders.empty()) throw Error("demo: synth produced no scene");
  timer.done("synth");
  const fs::path scene = reports[0].folders[0];
  tc.scene = scene.string();
  tc.out = (out / "run").string();

  // The builtin SfM from the blurry images, as its own stage (train would run the same itself).
  const bool runs_sfm = tc.init_model.empty() && !tc.events &&
                        (tc.init == train::InitSource::kBuiltin || tc.init == train::InitSource::kColmap);
  if (runs_sfm) {
    sfm::InitOptions io = tc.sfm;
    io.method = tc.init == train::InitSource::kBuiltin ? sfm::InitMethod::kBuiltin : sfm::InitMethod::kColmap;
    io.quiet = quiet;
    if (!quiet) std::fprintf(stderr, "demo: initialising with the %s SfM from the blurry images\n", to_string(tc.init));
    timer.start();
    sfm::InitResult r;
    try {
      r = sfm::initialize(scene, io);
    } catch (const Error& e) {
      throw Error(std::string("demo: the ") + to_string(tc.init) + " initialisation failed on " + scene.string() +
                  " (preset " + so.preset + ", level " + std::to_string(so.levels[0]) + ", seed " +
                  std::to_string(so.seed) + "): " + e.what() + "; reproduce with `prism3d init " + scene.string() +
                  " --out SPARSE`");
    }
    const fs::path model = out / "init";
    io::write_colmap_model_binary(r.model, model);
    timer.done("init");
    if (!quiet)
      std::fprintf(stderr, "demo: %d of %d views registered, %zu points (%.1f s)\n", r.stats.registered_images,
                   r.stats.total_images, r.stats.points, r.stats.seconds);
    tc.init_model = model.string();
  }
  if (!quiet) std::fprintf(stderr, "demo: training on %s -> %s\n", tc.scene.c_str(), tc.out.c_str());
  timer.start();
  run_training(tc, quiet);
  timer.done(runs_sfm ? "train+eval" : "init+train+eval");

  const fs::path run = tc.out;
  timer.start();
  write_compare_image(scene, run, run / "compare.png");
  timer.done("compare.png");
  // The studio on the finished run, headless (EGL, else OSMesa), when this build has it.
  if (const Command* shot = find_command("screenshot")) {
    timer.start();
    Args sa({run.string(), "--panel", "studio", "--out", (run / "studio.png").string(), "--quiet"});
    try {
      shot->run(sa);
      timer.done("studio.png");
    } catch (const Error& e) {
      std::fprintf(stderr, "demo: no studio screenshot (%s)\n", e.what());
    }
  }
  if (frames > 0) {
    timer.start();
    FlythroughOptions fo;
    fo.input = run;
    fo.path = CameraPathKind::kInterpolate;
    fo.frames = frames;
    fo.out = run / "flythrough.mp4";
    fo.threads = tc.threads;
    fo.quiet = true;
    render_flythrough(fo);
    timer.done("flythrough.mp4");
  }
  print_results(run, stages);
  // With a display and a studio build, open the finished run in the studio.
  const bool have_view = find_command("view") != nullptr;
  if (!headless && std::getenv("DISPLAY") && have_view) {
    std::fprintf(stderr, "demo: opening the studio (close the window to finish)\n");
    const std::string cmd = "\"" + fs::read_symlink("/proc/self/exe").string() + "\" view \"" + run.string() + "\"";
    return std::system(cmd.c_str()) == 0 ? 0 : 1;
  }
  return 0;
}

}  // namespace

int demo_command(Args& a) { return demo_main(a); }
std::string demo_usage() {
  return "usage: prism3d demo [--out DIR] [--headless] [--preset room|object|forward] [--level L]\n"
         "                    [--views N] [--size WxH] [--seed S] [--flythrough-frames N]\n"
         "                    [train and init options, e.g. --iters N, --init gt-oracle]\n"
         "  Synthesises a scene with the benchmark shake at blur level L (11) from N (20) views\n"
         "  of WxH (160x120) pixels, initialises it with the builtin SfM from the blurry\n"
         "  images, trains the default method (Bezier, MCMC, n = 15; 6000 iterations), and\n"
         "  prints the deblurring and novel-view gains over the blurry input, the pose error\n"
         "  and the time of each stage. Writes DIR/scene, DIR/init (the SfM model) and\n"
         "  DIR/run with compare.png (blurry | deblurred | GT), studio.png (headless studio)\n"
         "  and flythrough.mp4 (N frames through the views, 72; 0: none).\n"
         "  --events: the scene gets events and training initialises from their EDI images.\n"
         "Needs an X display for scene synthesis (VTK): scripts/demo.sh uses xvfb-run when there is none.";
}

}  // namespace prism3d::app
