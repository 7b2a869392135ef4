// The live scene source: a train::Trainer driven by commands and observed through snapshots.
#include <mutex>

#include "core/train/trainer.hpp"
#include "ui/scene/scene_source.hpp"

namespace prism3d::ui {
namespace {

class TrainerSource final : public SceneSource {
 public:
  explicit TrainerSource(train::TrainConfig config)
      : label_(config.scene), out_(config.out), trainer_(std::make_unique<train::Trainer>(std::move(config))) {}

  std::shared_ptr<const train::Snapshot> snapshot() const override { return trainer_->snapshot(); }
  std::string label() const override { return label_; }
  bool trainable() const override { return true; }
  std::filesystem::path scene_dir() const override { return label_; }
  std::filesystem::path run_dir() const override { return out_; }

  void start() override { trainer_->start(); }
  void pause() override { trainer_->pause(); }
  void resume() override { trainer_->resume(); }
  void step(int iterations) override { trainer_->step(iterations); }
  void stop() override { trainer_->stop(); }
  bool can_start() const override { return trainer_->can_start(); }
  bool can_pause() const override { return trainer_->can_pause(); }
  void delete_gaussians(std::vector<std::uint64_t> ids) override { trainer_->delete_gaussians(std::move(ids)); }
  void undo_delete() override { trainer_->undo_delete(); }
  void set_parameter(const std::string& name, double value) override { trainer_->set_parameter(name, value); }
  void reset_trajectory(int image_index) override { trainer_->reset_trajectory(image_index); }
  // A completed run with outputs has written its metrics.json: read once.
  std::map<std::string, ViewScore> view_scores() const override {
    std::lock_guard lock(scores_mutex_);
    if (!scores_read_ && !out_.empty() && snapshot()->state == train::TrainerState::kCompleted) {
      scores_read_ = true;
      try {
        scores_ = read_view_scores(out_ / "metrics.json");
      } catch (const std::exception&) {
      }
    }
    return scores_;
  }

 private:
  std::string label_;
  std::filesystem::path out_;
  mutable std::mutex scores_mutex_;
  mutable bool scores_read_ = false;
  mutable std::map<std::string, ViewScore> scores_;
  std::unique_ptr<train::Trainer> trainer_;
};

}  // namespace

std::shared_ptr<SceneSource> make_trainer_source(train::TrainConfig config) {
  return std::make_shared<TrainerSource>(std::move(config));
}

}  // namespace prism3d::ui
