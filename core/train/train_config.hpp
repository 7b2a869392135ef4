#pragma once
// Every parameter of a training run (written to RUN/config.json; defaults: docs/method.md#defaults).
#include <cstdint>
#include <string>

#include "core/sfm/init_options.hpp"

namespace prism3d::train {

struct TrainConfig {
  std::string scene;              // scene folder
  std::string out;                // run folder ("" = no outputs, e.g. studio sessions)
  int iterations = 7000;
  int downsample = 2;
  int virtual_views = 15;
  std::string traj = "bezier";    // bezier | spline | linear | static
  int control_points = 9;
  bool recentre = false;
  std::string densify = "mcmc";   // mcmc | adc
  int cap_max = 250000;
  int min_init_points = 4000;     // a sparser SfM cloud is filled around its points (0: off)
  int max_gaussians = 0;          // hard ceiling for any strategy, incl. ADC (0: none)
  int max_image_mb = 0;           // decoded training images above this are an error (0: none)
  std::string init = "builtin";   // builtin | colmap | import | gt-oracle
  bool events = false;
  bool event_loss = false;
  double event_c = 0;             // --event-loss threshold (0: none; the app sets the EDI estimate)
  double event_weight = 0.1;      // --event-weight
  std::string init_model;         // COLMAP model dir used instead of running `init` (--events: the
                                  // model initialized from the EDI images)
  int sh_degree = 3;
  std::uint64_t seed = 0;
  int threads = 0;                // 0 = all cores
  int checkpoint_every = 1000;
  int eval_every = 0;
  int publish_every = 10;         // snapshot period in iterations
  // 5e-3, not BAD-Gaussians' 1e-3: ours steps an image's knots only when it is visited, theirs
  // with momentum on every iteration (docs/benchmarks.md#measurements-behind-the-codes-choices).
  double pose_lr = 5e-3;
  double straight_warmup = 0.25;   // fraction of the run with exposure curves kept straight
  int nvs_pose_steps = 200;
  std::string bg = "random";      // random | black | white
  std::string resume;             // run folder to resume from
  sfm::InitOptions sfm;           // init builtin|colmap (and --events): the SfM's options (not in config.json)
};

}  // namespace prism3d::train

#include "core/io/json.hpp"

namespace prism3d::train {
io::Json config_to_json(const TrainConfig& c);
// Missing keys keep their defaults; wrong types throw prism3d::Error naming the key.
TrainConfig config_from_json(const io::Json& j);
}  // namespace prism3d::train
