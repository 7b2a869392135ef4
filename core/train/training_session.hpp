#pragma once
// One PRISM3D optimisation, synchronously: the Gaussians, one exposure trajectory per image,
// their optimisers, the densification strategy and the RNG. The Trainer runs it on a thread;
// tests and benchmarks call it directly. Not thread-safe by itself.
#include <Eigen/Core>
#include <algorithm>
#include <memory>
#include <vector>

#include "core/math/trajectory.hpp"
#include "core/render/rasterizer.hpp"
#include "core/train/adam.hpp"
#include "core/train/background.hpp"
#include "core/train/blur_model.hpp"
#include "core/train/checkpoint.hpp"
#include "core/train/dataset.hpp"
#include "core/train/event_loss.hpp"
#include "core/train/loss.hpp"
#include "core/train/rng.hpp"
#include "core/train/snapshot.hpp"
#include "core/train/stage_times.hpp"
#include "core/train/strategy.hpp"
#include "core/train/train_config.hpp"

namespace prism3d::train {

struct IterationStats {
  int iteration = 0;
  int image = 0;
  double loss = 0;
  double psnr_blur = 0;
  bool skipped_nonfinite = false;
  StrategyStepResult strategy;
  StageTimes times;
};

class TrainingSession {
 public:
  // Loads the dataset and initialises Gaussians and trajectories (or resumes from
  // config.resume/checkpoint.p3d). Throws prism3d::Error on bad input.
  explicit TrainingSession(TrainConfig config);
  // From an already loaded dataset (tests, benchmarks).
  TrainingSession(TrainConfig config, TrainDataset dataset);
  ~TrainingSession();

  IterationStats run_iteration();
  int iteration() const { return iteration_; }
  bool finished() const { return iteration_ >= config_.iterations; }
  const TrainConfig& config() const { return config_; }
  const TrainDataset& dataset() const { return dataset_; }
  const render::Gaussians& gaussians() const { return gaussians_; }
  const std::vector<std::unique_ptr<math::Trajectory>>& trajectories() const { return trajectories_; }
  render::Rasterizer& rasterizer() { return *rasterizer_; }
  int nan_steps_skipped() const { return nan_skipped_; }
  int gaussian_ceiling_iteration() const { return ceiling_iteration_; }
  // The most Gaussians any step may leave: cap_max (MCMC) and --max-gaussians, whichever is lower.
  std::size_t growth_ceiling() const {
    std::size_t c = std::size_t(std::max(1, config_.cap_max));
    if (config_.max_gaussians > 0) c = std::min(c, std::size_t(config_.max_gaussians));
    return c;
  }
  int active_sh_degree() const;
  double seconds() const { return seconds_; }
  const std::vector<LossPoint>& history() const { return history_; }

  // Edits (applied between iterations by whoever owns the session). A delete names Gaussian ids
  // (render::Gaussians::ids), so a selection made on an older snapshot removes exactly the
  // Gaussians it selected that still exist, however relocation or densification moved rows
  // since; ids that no longer exist are ignored.
  void delete_gaussians(const std::vector<std::uint64_t>& ids);
  void crop_gaussians(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi);
  // Puts back the Gaussians of the latest delete or crop (appended at the end with their ids,
  // fresh optimizer moments); returns how many, 0 when there is nothing to undo. The last
  // kUndoDepth edits are kept, and checkpoints carry them (undo works after a resume).
  std::size_t undo_delete();
  std::size_t undo_depth() const { return deleted_.size(); }
  static constexpr std::size_t kUndoDepth = 8;
  void reset_trajectory(int image);
  // Replaces the Gaussians (fresh optimiser moments and strategy state) and continues from
  // `iteration`: benchmarks start from a trained state this way.
  void reset_gaussians(render::Gaussians g, int iteration);
  void set_parameter(const std::string& name, double value);

  // Camera of image k at exposure time u (for previews and outputs).
  render::Camera view_camera(int image, double u) const;
  std::vector<render::Camera> virtual_cameras(int image) const;

  std::shared_ptr<Snapshot> make_snapshot(TrainerState state, bool include_gaussians) const;

  void save_checkpoint(const std::filesystem::path& path) const;
  void load_checkpoint(const std::filesystem::path& path);

 private:
  void init_fresh();
  void init_common();
  void update_learning_rates();
  void step_trajectory(int image, const std::vector<double>& grad);
  void delete_rows(const std::vector<std::uint8_t>& mask);
  void load_undo_stack(const CheckpointArchive& a, const std::filesystem::path& path);

  TrainConfig config_;
  TrainDataset dataset_;
  render::Gaussians gaussians_;
  render::GaussianGrads grads_;
  std::unique_ptr<GaussianAdam> adam_;
  std::vector<std::unique_ptr<math::Trajectory>> trajectories_;
  std::vector<AdamGroup> traj_adam_;
  std::unique_ptr<Strategy> strategy_;
  std::unique_ptr<render::Rasterizer> rasterizer_;
  PhotometricLoss loss_;
  // Per-iteration buffers kept between iterations so the loop allocates nothing.
  BlurRender fwd_;
  PhotometricLossResult loss_out_;
  Rng rng_;
  BackgroundMode bg_mode_ = BackgroundMode::kRandom;
  std::vector<int> order_;  // image order of the current epoch
  std::vector<float> image_loss_;
  std::vector<LossPoint> history_;
  double scene_scale_ = 1;
  int iteration_ = 0;
  int nan_skipped_ = 0;
  int ceiling_iteration_ = -1;  // first iteration whose growth --max-gaussians held back
  double seconds_ = 0;          // accumulated training wall time (survives resume)
  std::uint64_t gaussians_version_ = 1;
  std::vector<render::Gaussians> deleted_;   // undo stack of deleted batches, oldest first
  std::vector<EventTargets> event_targets_;  // per view, --event-loss only
};

}  // namespace prism3d::train
