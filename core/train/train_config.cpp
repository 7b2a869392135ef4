// The training options table: one row per TrainConfig field (flag, config.json key, help, checks,
// live setting). Rows are in config.json order; --help lists those with a flag in the same order.
#include "core/train/train_config.hpp"

#include <algorithm>

#include "core/common/error.hpp"
#include "core/io/option_json.hpp"

namespace prism3d::train {

const OptionTable<TrainConfig>& train_options() {
  using C = TrainConfig;
  static const OptionTable<C> rows = {
      option("", "scene", &C::scene, "", "scene folder (the SCENE argument)"),
      option("out", "out", &C::out, "RUN",
             "run folder (config.json, checkpoint.p3d, point_cloud.ply, metrics.json, ...)"),
      option("iters", "iterations", &C::iterations, "N", "iterations")
          .live_set([](C& c, double v, const LiveContext& at) {
            c.iterations = std::max(at.iteration, static_cast<int>(v));  // never below what has run
          }),
      option("downsample", "downsample", &C::downsample, "F", "image downsampling factor"),
      option("max-train-side", "max_train_side", &C::max_train_side, "PX",
             "raise --downsample until the longest image side is at most PX, 0: never")
          .at_least(0, "(0: --downsample as given)"),
      option("virtual-views", "virtual_views", &C::virtual_views, "N", "sharp renders averaged per blurry image")
          .live_set([](C& c, double v, const LiveContext&) { c.virtual_views = std::max(1, static_cast<int>(v)); }),
      option("backward-views", "backward_views", &C::backward_views, "K",
             "backpropagate K of the virtual views (one per run of n/K, drawn each iteration, gradient scaled "
             "by the run length), 0: all")
          .at_least(0, "(0: every virtual view)"),
      option("traj", "traj", &C::traj, "KIND", "exposure trajectory"),
      option("control-points", "control_points", &C::control_points, "N", "Bezier knots"),
      option("recentre", "recentre", &C::recentre, "", "pin mid-exposure to the initial pose"),
      option("densify", "densify", &C::densify, "KIND", "densification strategy"),
      option("cap-max", "cap_max", &C::cap_max, "N", "MCMC Gaussian cap"),
      option("min-init-points", "min_init_points", &C::min_init_points, "N",
             "fill a sparser SfM cloud around its points up to N, 0: off")
          .at_least(0, "(0: use the SfM cloud as it is)"),
      option("max-gaussians", "max_gaussians", &C::max_gaussians, "N",
             "memory ceiling for any densifier, ADC included, 0: none")
          .at_least(0, "(0: no ceiling)"),
      option("max-image-mb", "max_image_mb", &C::max_image_mb, "MB",
             "refuse training images that decode to more than MB, 0: none")
          .at_least(0, "(0: no limit)"),
      option("init", "init", &C::init, "METHOD", "where the initial poses and points come from"),
      option("events", "events", &C::events, "",
             "PRISM3D-E: initialize from EDI images of events/ (in RUN/edi/), train on the blurry ones"),
      option("event-loss", "event_loss", &C::event_loss, "",
             "add the event term (log change between virtual views vs c x events)"),
      option("event-c", "event_c", &C::event_c, "C", "the event term's threshold, 0: the median EDI estimate")
          .at_least(0),
      option("event-weight", "event_weight", &C::event_weight, "W", "the event term's weight").at_least(0),
      option("", "init_model", &C::init_model, "",
             "COLMAP model used instead of running init (--events: the one from the EDI images)"),
      option("sh-degree", "sh_degree", &C::sh_degree, "D", "spherical-harmonics degree, 0..3")
          .live_set([](C& c, double v, const LiveContext&) { c.sh_degree = std::clamp(static_cast<int>(v), 0, 3); }),
      option("seed", "seed", &C::seed, "S", "RNG seed"),
      option("threads", "threads", &C::threads, "N", "rasterizer threads, 0: all cores"),
      option("checkpoint-every", "checkpoint_every", &C::checkpoint_every, "N", "checkpoint period"),
      option("eval-every", "eval_every", &C::eval_every, "N",
             "append deblur/novel PSNR to RUN/eval.csv every N iterations, 0: off"),
      option("", "publish_every", &C::publish_every, "", "snapshot period in iterations"),
      option("pose-lr", "pose_lr", &C::pose_lr, "LR", "trajectory Adam lr, decays x0.01")
          .live_set([](C& c, double v, const LiveContext&) { c.pose_lr = v; }),
      option("straight-warmup", "straight_warmup", &C::straight_warmup, "F",
             "keep exposure curves straight for this fraction of the run")
          .within(0, 1),
      option("nvs-pose-steps", "nvs_pose_steps", &C::nvs_pose_steps, "N", "test-pose refinement steps at evaluation"),
      option("bg", "bg", &C::bg, "MODE", "training background"),
      option("backend", "backend", &C::backend, "NAME", "rasterizer"),
      option("resume", "", &C::resume, "RUN", "continue RUN from its checkpoint (same settings)"),
  };
  return rows;
}

io::Json config_to_json(const TrainConfig& c) { return io::options_to_json(train_options(), c); }

TrainConfig config_from_json(const io::Json& j) {
  TrainConfig c;
  if (!j.is_object()) throw Error("config is not a JSON object");
  io::options_from_json(train_options(), j, c);
  return c;
}

}  // namespace prism3d::train
