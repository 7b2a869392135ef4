#include "app/commands/train_options.hpp"

#include <filesystem>

namespace prism3d::app {

namespace {
void require_one_of(const std::string& opt, const std::string& v, std::initializer_list<const char*> ok) {
  for (const char* o : ok)
    if (v == o) return;
  std::string list;
  for (const char* o : ok) list += std::string(list.empty() ? "" : " | ") + o;
  throw UsageError("--" + opt + ": unknown value '" + v + "' (" + list + ")");
}
}  // namespace

train::TrainConfig parse_train_options(Args& a, train::TrainConfig c) {
  c.out = a.get_or("out", c.out);
  c.iterations = a.get_int("iters", c.iterations);
  c.downsample = a.get_int("downsample", c.downsample);
  c.virtual_views = a.get_int("virtual-views", c.virtual_views);
  c.traj = a.get_or("traj", c.traj);
  require_one_of("traj", c.traj, {"bezier", "spline", "linear", "static"});
  c.control_points = a.get_int("control-points", c.control_points);
  c.recentre = a.flag("recentre") || c.recentre;
  c.densify = a.get_or("densify", c.densify);
  require_one_of("densify", c.densify, {"mcmc", "adc"});
  c.cap_max = a.get_int("cap-max", c.cap_max);
  c.min_init_points = a.get_int("min-init-points", c.min_init_points);
  if (c.min_init_points < 0) throw UsageError("--min-init-points must be >= 0 (0: use the SfM cloud as it is)");
  c.max_gaussians = a.get_int("max-gaussians", c.max_gaussians);
  if (c.max_gaussians < 0) throw UsageError("--max-gaussians must be >= 0 (0: no ceiling)");
  c.max_image_mb = a.get_int("max-image-mb", c.max_image_mb);
  if (c.max_image_mb < 0) throw UsageError("--max-image-mb must be >= 0 (0: no limit)");
  c.init = a.get_or("init", c.init);
  require_one_of("init", c.init, {"builtin", "colmap", "import", "gt-oracle"});
  c.events = a.flag("events") || c.events;
  c.event_loss = a.flag("event-loss") || c.event_loss;
  c.sh_degree = a.get_int("sh-degree", c.sh_degree);
  c.seed = static_cast<std::uint64_t>(a.get_int("seed", static_cast<int>(c.seed)));
  c.threads = a.get_int("threads", c.threads);
  c.checkpoint_every = a.get_int("checkpoint-every", c.checkpoint_every);
  c.eval_every = a.get_int("eval-every", c.eval_every);
  c.pose_lr = a.get_double("pose-lr", c.pose_lr);
  c.straight_warmup = a.get_double("straight-warmup", c.straight_warmup);
  if (c.straight_warmup < 0 || c.straight_warmup > 1) throw UsageError("--straight-warmup must be in [0, 1]");
  c.nvs_pose_steps = a.get_int("nvs-pose-steps", c.nvs_pose_steps);
  c.bg = a.get_or("bg", c.bg);
  require_one_of("bg", c.bg, {"random", "black", "white"});
  c.resume = a.get_or("resume", c.resume);
  if (!c.resume.empty() && c.out.empty()) c.out = c.resume;
  c.event_c = a.get_double("event-c", c.event_c);
  c.event_weight = a.get_double("event-weight", c.event_weight);
  if (c.event_c < 0 || c.event_weight < 0) throw UsageError("--event-c and --event-weight must be >= 0");
  if (c.events && (c.init == "import" || c.init == "gt-oracle"))
    throw UsageError("--events initializes from the EDI images: use --init builtin or colmap");
  return c;
}

std::string train_options_help() {
  return
      "  --out RUN             run folder (config.json, checkpoint.p3d, point_cloud.ply, metrics.json, ...)\n"
      "  --iters N             iterations (7000)\n"
      "  --downsample F        image downsampling factor (2)\n"
      "  --virtual-views N     sharp renders averaged per blurry image (15)\n"
      "  --traj KIND           bezier | spline | linear | static (bezier)\n"
      "  --control-points N    Bezier knots (9)\n"
      "  --recentre            pin mid-exposure to the initial pose\n"
      "  --densify KIND        mcmc | adc (mcmc)\n"
      "  --cap-max N           MCMC Gaussian cap (250000)\n"
      "  --min-init-points N   fill a sparser SfM cloud around its points up to N (4000; 0: off)\n"
      "  --max-gaussians N     memory ceiling for any densifier, ADC included (0: none)\n"
      "  --max-image-mb MB     refuse training images that decode to more than MB (0: none)\n"
      "  --init METHOD         builtin (dense-flow SfM) | colmap (COLMAP 3.8 baseline) | import (SCENE/sparse)\n"
      "                        | gt-oracle (gt/sparse poses+points: the oracle baseline) (builtin)\n"
      "  --events              PRISM3D-E: initialize from EDI pseudo-sharp images (events/), train on the\n"
      "                        blurry images; EDI images and model in RUN/edi/ (--edi-method, --edi-c)\n"
      "  --event-loss          add the event term (log change between virtual views vs c x events)\n"
      "  --event-c C           its threshold (0: the median EDI estimate)  --event-weight W (0.1)\n"
      "  --sh-degree D         0..3 (3)\n"
      "  --seed S              RNG seed (0)\n"
      "  --threads N           rasterizer threads (0 = all cores)\n"
      "  --checkpoint-every N  checkpoint period (1000)\n"
      "  --eval-every N        append deblur/novel PSNR to RUN/eval.csv every N iterations (0: off)\n"
      "  --pose-lr LR          trajectory Adam lr, decays x0.01 (5e-3)\n"
      "  --straight-warmup F   keep exposure curves straight for this fraction of the run (0.25)\n"
      "  --nvs-pose-steps N    test-pose refinement steps at evaluation (200)\n"
      "  --bg MODE             random | black | white (random)\n"
      "  --resume RUN          continue RUN from its checkpoint (same settings)\n"
      "  --quiet, --verbose";
}

}  // namespace prism3d::app
