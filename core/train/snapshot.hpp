#pragma once
// What the trainer publishes for readers (CLI progress, the studio): an immutable copy of the
// state every few iterations. Readers hold a shared_ptr<const Snapshot>; nothing in it changes.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/enum_names.hpp"
#include "core/render/camera.hpp"
#include "core/render/gaussians.hpp"
#include "core/train/train_config.hpp"

namespace prism3d::train {

enum class TrainerState { kIdle, kReady, kRunning, kPaused, kStopping, kCompleted, kError };
PRISM3D_ENUM_NAMES(TrainerState, {TrainerState::kIdle, "idle"}, {TrainerState::kReady, "ready"},
                   {TrainerState::kRunning, "running"}, {TrainerState::kPaused, "paused"},
                   {TrainerState::kStopping, "stopping"}, {TrainerState::kCompleted, "completed"},
                   {TrainerState::kError, "error"})

struct LossPoint {
  int iteration = 0;
  float loss = 0;
  float psnr_blur = 0;  // PSNR of the re-blurred render vs the blurry input
  int gaussians = 0;
  double seconds = 0;  // wall time since start
  float iters_per_second = 0;
};

struct ImageTrajectory {
  std::string name;
  std::vector<Eigen::Matrix4d> virtual_poses;               // camera-to-world, the n virtual cameras u_k = k/(n-1)
  std::vector<Eigen::Matrix4d> knots;                       // camera-to-world pose of each control knot
  Eigen::Matrix4d init_pose = Eigen::Matrix4d::Identity();  // T_wc,init
  std::vector<Eigen::Matrix4d> gt_subframes;                // when gt/subframes.txt exists (camera-to-world)
  float last_loss = 0;                                      // latest loss of this image (per-image table)
};

// The settings a user can read (and some change, Trainer::set_parameter) while training runs.
struct TrainSettings {
  int iterations = 0, virtual_views = 0, control_points = 0, sh_degree = 0;
  double pose_lr = 0;
  math::TrajectoryKind traj = math::TrajectoryKind::kBezier;
  Densify densify = Densify::kMcmc;
};

struct Snapshot {
  std::uint64_t version = 0;            // increases with every publish; the UI re-uploads on change
  std::uint64_t gaussians_version = 0;  // changes only when Gaussians changed
  TrainerState state = TrainerState::kIdle;
  std::string error_message;  // set in kError
  int iteration = 0;
  int total_iterations = 0;
  double eta_seconds = 0;
  int nan_steps_skipped = 0;
  int gaussian_ceiling_iteration = -1;  // first iteration that hit --max-gaussians (-1: never)
  int sh_degree = 0;
  int undo_depth = 0;  // deletes/crops that undo_delete() can put back
  std::shared_ptr<const render::Gaussians> gaussians;
  std::vector<Eigen::Vector3f> sfm_points;  // initial point cloud
  std::vector<Eigen::Matrix<unsigned char, 3, 1>> sfm_colors;
  std::vector<ImageTrajectory> trajectories;  // one per training image, in image order
  render::Camera intrinsics;                  // training resolution intrinsics (R,t unused)
  std::vector<LossPoint> history;
  TrainSettings settings;
};

}  // namespace prism3d::train
