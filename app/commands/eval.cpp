// `prism3d eval RUN [--scene SCENE]`: recomputes RUN/metrics.json from RUN's checkpoint and gt/.
#include <cstdio>
#include <filesystem>

#include "app/commands/commands.hpp"
#include "core/common/error.hpp"
#include "core/io/json.hpp"
#include "core/train/evaluation.hpp"
#include "core/train/run_outputs.hpp"

namespace prism3d::app {
namespace {
namespace fs = std::filesystem;

int eval_main(Args& a) {
  const fs::path run = a.positional(0, "RUN");
  if (!fs::exists(run / "config.json") || !fs::exists(run / "checkpoint.p3d"))
    throw Error(run.string() + ": not a run folder (needs config.json and checkpoint.p3d)");
  train::TrainConfig cfg = train::config_from_json(io::read_json_file(run / "config.json"));
  cfg.scene = a.get_or("scene", cfg.scene);
  cfg.resume = run.string();
  cfg.out = run.string();
  cfg.nvs_pose_steps = a.get_int("nvs-pose-steps", cfg.nvs_pose_steps);
  cfg.threads = a.get_int("threads", cfg.threads);
  a.flag("quiet");
  a.finish();
  train::TrainingSession session(cfg);
  train::EvalOptions eo;
  eo.nvs_pose_steps = cfg.nvs_pose_steps;
  eo.deblurred_dir = run / "deblurred";
  eo.novel_dir = run / "novel";
  fs::create_directories(eo.deblurred_dir);
  if (!session.dataset().gt.test_images.empty()) fs::create_directories(eo.novel_dir);
  train::Metrics m = train::evaluate_session(session, eo);
  io::Json j = train::metrics_to_json(m, session, train::peak_rss_mib());
  io::write_json_file(run / "metrics.json", j);
  std::printf("%s\n", io::dump_json(j, -1).c_str());
  return 0;
}

}  // namespace

int eval_command(Args& a) { return eval_main(a); }
std::string eval_usage() {
  return "usage: prism3d eval RUN [--scene SCENE] [--nvs-pose-steps N] [--threads N]\n"
         "  Loads RUN/checkpoint.p3d (with RUN/sparse as the initial model), renders the\n"
         "  deblurred (u = 0.5) and novel views, writes RUN/metrics.json and prints it.";
}

}  // namespace prism3d::app
