// `prism3d train SCENE --out RUN`: the whole pipeline headless, driven through the Trainer API.
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <thread>

#include "app/commands/commands.hpp"
#include "app/commands/init_options.hpp"
#include "app/commands/train_options.hpp"
#include "core/io/colmap_model.hpp"
#include "core/common/error.hpp"
#include "core/common/log.hpp"
#include "core/common/progress.hpp"
#include "core/io/json.hpp"
#include "core/train/trainer.hpp"

namespace prism3d::app {

int run_training(const train::TrainConfig& cfg, bool quiet) {
  train::Trainer trainer(cfg);
  // Wait for initialisation (dataset load, Gaussians from points).
  auto snap = trainer.snapshot();
  while (snap->state == train::TrainerState::kIdle) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    snap = trainer.snapshot();
  }
  if (snap->state == train::TrainerState::kError) throw Error(snap->error_message);
  if (!quiet)
    std::fprintf(stderr, "train: %zu images, %zu initial Gaussians, %d iterations, %d virtual views (%s, %s)\n",
                 snap->trajectories.size(), snap->gaussians ? snap->gaussians->size() : size_t{0}, cfg.iterations,
                 cfg.virtual_views, to_string(cfg.traj), to_string(cfg.densify));
  trainer.start();
  Progress bar("train", cfg.iterations, quiet);
  bool ceiling_said = false;
  auto say_ceiling = [&](const train::Snapshot& s) {
    if (ceiling_said || s.gaussian_ceiling_iteration < 0) return;
    ceiling_said = true;
    std::fprintf(stderr, "\ntrain: reached --max-gaussians %d at iteration %d: densification adds no more Gaussians\n",
                 cfg.max_gaussians, s.gaussian_ceiling_iteration);
  };
  while (true) {
    snap = trainer.snapshot();
    say_ceiling(*snap);
    if (snap->state == train::TrainerState::kCompleted || snap->state == train::TrainerState::kError) break;
    char extra[128] = "";
    if (!snap->history.empty()) {
      const auto& h = snap->history.back();
      std::snprintf(extra, sizeof extra, "loss %.4f psnr %.2f gs %d", h.loss, h.psnr_blur, h.gaussians);
    }
    bar.update(snap->iteration, extra);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  trainer.wait();
  snap = trainer.snapshot();
  if (snap->state == train::TrainerState::kError) throw Error(snap->error_message);
  bar.update(snap->iteration);
  bar.finish();
  say_ceiling(*snap);
  if (snap->nan_steps_skipped > 0)
    std::fprintf(stderr, "train: %d non-finite steps were skipped and undone\n", snap->nan_steps_skipped);
  return 0;
}

namespace {

int train_main(Args& a) {
  train::TrainConfig base;
  if (auto resume = a.get("resume")) {
    // A resumed run continues with exactly the settings it was started with.
    base = train::config_from_json(io::read_json_file(std::filesystem::path(*resume) / "config.json"));
    base.resume = *resume;
    base.out = *resume;
  }
  train::TrainConfig cfg = parse_train_options(a, base);
  if (cfg.resume.empty() || !a.positionals().empty()) cfg.scene = a.positional(0, "SCENE");
  if (cfg.out.empty() && cfg.resume.empty()) throw UsageError("--out RUN is required");
  bool quiet = a.flag("quiet");
  if (a.flag("verbose")) set_log_level(LogLevel::kDebug);
  add_training_init_options(a, cfg, quiet);
  a.finish();
  return run_training(cfg, quiet);
}

}  // namespace

int train_command(Args& a) { return train_main(a); }
std::string train_usage() {
  return "usage: prism3d train SCENE --out RUN [options]\n" + train_options_help() + "\n" + edi_options_help() +
         "init builtin|colmap options (defaults in parentheses; --threads sets the SfM's too):\n" +
         init_options_help(false);
}

}  // namespace prism3d::app
