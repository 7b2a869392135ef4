#pragma once
// The PRISM3D trainer: owns the Gaussians and trajectories and optimises them on its own thread.
// Driven only through commands (thread-safe, queued, applied between iterations) and observed
// only through immutable snapshots, so the GUI thread never races the training loop.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/train/dataset.hpp"
#include "core/train/snapshot.hpp"
#include "core/train/train_config.hpp"

namespace prism3d::train {

class TrainerImpl;

class Trainer {
 public:
  // Loads the scene and initialises (may take a while); state becomes kReady or kError.
  explicit Trainer(TrainConfig config);
  // With a dataset already in memory (tests, synthetic sessions).
  Trainer(TrainConfig config, TrainDataset dataset);
  ~Trainer();  // stops and joins the thread
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  // Commands (callable from any thread; they return immediately).
  void start();                                               // Ready/Paused -> Running
  void pause();                                               // Running -> Paused
  void resume();                                              // Paused -> Running
  void step(int iterations = 1);                              // Ready/Paused: run exactly N iterations then pause
  void stop();                                                // -> Stopping -> Completed (writes outputs if configured)
  void set_parameter(const std::string& name, double value);  // e.g. "pose_lr", "virtual_views"
  // Edit, applied between iterations: deletes the Gaussians with these ids (Gaussians::ids of any
  // snapshot; ids gone since are ignored), whatever rows training has moved them to.
  void delete_gaussians(std::vector<std::uint64_t> ids);
  void undo_delete();                                                     // puts back the latest delete/crop
  void crop_gaussians(Eigen::Vector3f box_min, Eigen::Vector3f box_max);  // keep only inside
  void reset_trajectory(int image_index);

  bool can_start() const;
  bool can_pause() const;

  // The newest snapshot (never null after construction). Lock-free for readers in practice:
  // a short mutex guards only the shared_ptr swap.
  std::shared_ptr<const Snapshot> snapshot() const;
  // Blocks until the trainer reaches Completed or Error (CLI use).
  void wait();

 private:
  std::unique_ptr<TrainerImpl> impl_;
};

}  // namespace prism3d::train
