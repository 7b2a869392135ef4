#pragma once
// What the studio looks at: a static scene (a PLY or a finished run) or a live Trainer. The UI
// reads only immutable snapshots and sends only commands, whichever it is.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/render/gaussians.hpp"
#include "core/train/snapshot.hpp"
#include "core/train/train_config.hpp"
#include "ui/scene/view_scores.hpp"

namespace prism3d::ui {

class SceneSource {
 public:
  virtual ~SceneSource() = default;
  // Never null.
  virtual std::shared_ptr<const train::Snapshot> snapshot() const = 0;
  virtual std::string label() const = 0;  // what was opened, for the title bar
  virtual bool trainable() const { return false; }
  // The scene folder (for the blurry inputs images/ and gt/sharp/), empty when unknown.
  virtual std::filesystem::path scene_dir() const { return {}; }
  // The run folder (RUN/edi/images/ for the EDI images of PRISM3D-E), empty when unknown.
  virtual std::filesystem::path run_dir() const { return {}; }

  // Per-view deblurred PSNR / SSIM by image name, once a run has them (metrics.json); else empty.
  virtual std::map<std::string, ViewScore> view_scores() const { return {}; }

  // Training commands (no-ops for a static scene).
  virtual void start() {}
  virtual void pause() {}
  virtual void resume() {}
  virtual void step(int iterations) {}
  virtual void stop() {}
  virtual bool can_start() const { return false; }
  virtual bool can_pause() const { return false; }
  // A training setting (train::Trainer::set_parameter names); ignored by static scenes.
  virtual void set_parameter(const std::string& name, double value) {}

  // Edits: applied by the trainer between iterations, or at once to a static scene's copy. A
  // delete names Gaussian ids (render::Gaussians::ids of the snapshot the selection was made on),
  // so it removes the selected Gaussians even after training has moved rows.
  virtual void delete_gaussians(std::vector<std::uint64_t> ids) = 0;
  // Puts back the latest delete (snapshot.undo_depth says how many can be undone).
  virtual void undo_delete() = 0;
  virtual void reset_trajectory(int image_index) {}
};

// A fixed scene (its Gaussians get ids 0..N-1 when they have none); delete_gaussians publishes a
// new snapshot with a new gaussians_version.
std::shared_ptr<SceneSource> make_static_source(render::Gaussians g, int sh_degree, std::string label,
                                                std::vector<train::ImageTrajectory> trajectories = {},
                                                render::Camera intrinsics = {});

// A 3DGS PLY, or a run folder (point_cloud.ply; trajectories.tum, sparse/ and metrics.json when
// present; a broken metrics.json only loses the scores).
// Throws prism3d::Error naming the path when it is neither.
std::shared_ptr<SceneSource> open_static_source(const std::filesystem::path& path);

// TUM trajectories of a run (`t tx ty tz qx qy qz qw`, t = k + u, camera-to-world) grouped
// per image k. Throws prism3d::Error with file:line on a malformed line.
std::vector<train::ImageTrajectory> read_tum_trajectories(const std::filesystem::path& file);

// A live trainer on a scene folder.
std::shared_ptr<SceneSource> make_trainer_source(train::TrainConfig config);

}  // namespace prism3d::ui
