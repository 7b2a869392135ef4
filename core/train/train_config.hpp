#pragma once
// Every parameter of a training run. Each field is declared here once and described once, by its
// row in train_options() (train_config.cpp): that row is its command-line flag, its --help line,
// its config.json key and, for a few, its live setting in the studio (docs/cli.md).
#include <cstdint>
#include <string>

#include "core/common/enum_names.hpp"
#include "core/common/option_table.hpp"
#include "core/math/trajectory.hpp"
#include "core/render/rasterizer_factory.hpp"
#include "core/sfm/init_options.hpp"
#include "core/train/background.hpp"

namespace prism3d::train {

// Densification strategy.
enum class Densify { kMcmc, kAdc };
PRISM3D_ENUM_NAMES(Densify, {Densify::kMcmc, "mcmc"}, {Densify::kAdc, "adc"})

// Where the initial poses and points come from: the dense-flow SfM, COLMAP (baseline), a model in
// SCENE/sparse, or gt/sparse (the oracle baseline, the paper's "*" rows).
enum class InitSource { kBuiltin, kColmap, kImport, kGtOracle };
PRISM3D_ENUM_NAMES(InitSource, {InitSource::kBuiltin, "builtin"}, {InitSource::kColmap, "colmap"},
                   {InitSource::kImport, "import"}, {InitSource::kGtOracle, "gt-oracle"})

struct TrainConfig {
  std::string scene;
  std::string out;
  int iterations = 7000;
  int downsample = 2;
  int max_train_side = 1000;  // the downsampling factor is raised until the longest side fits; 0: no cap
  int virtual_views = 15;
  int backward_views = 0;  // 0: every virtual view is backpropagated
  math::TrajectoryKind traj = math::TrajectoryKind::kBezier;
  int control_points = 9;
  bool recentre = false;
  Densify densify = Densify::kMcmc;
  int cap_max = 250000;
  int min_init_points = 4000;
  int max_gaussians = 0;
  int max_image_mb = 0;
  InitSource init = InitSource::kBuiltin;
  bool events = false;
  bool event_loss = false;
  double event_c = 0;
  double event_weight = 0.1;
  std::string init_model;
  int sh_degree = 3;
  std::uint64_t seed = 0;
  int threads = 0;
  int checkpoint_every = 1000;
  int eval_every = 0;
  int publish_every = 10;
  // 5e-3, not BAD-Gaussians' 1e-3: ours steps an image's knots only when it is visited, theirs
  // with momentum on every iteration (docs/benchmarks.md#measurements-behind-the-codes-choices).
  double pose_lr = 5e-3;
  double straight_warmup = 0.25;
  int nvs_pose_steps = 200;
  BackgroundMode bg = BackgroundMode::kRandom;
  render::Backend backend = render::Backend::kCpu;
  std::string resume;
  sfm::InitOptions
      sfm;  // init builtin|colmap (and --events): the SfM's options, by add_init_options (not in config.json)
};

// The rows, in config.json order.
const OptionTable<TrainConfig>& train_options();

}  // namespace prism3d::train

#include "core/io/json.hpp"

namespace prism3d::train {
io::Json config_to_json(const TrainConfig& c);
// Missing keys keep their defaults; wrong types throw prism3d::Error naming the key.
TrainConfig config_from_json(const io::Json& j);
}  // namespace prism3d::train
