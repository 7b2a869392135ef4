#include "core/train/trainer.hpp"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <variant>

#include "core/common/error.hpp"
#include "core/train/run_outputs.hpp"
#include "core/train/training_session.hpp"

namespace prism3d::train {

namespace {
struct CmdStart {};
struct CmdPause {};
struct CmdResume {};
struct CmdStep {
  int n;
};
struct CmdStop {};
struct CmdSet {
  std::string name;
  double value;
};
struct CmdDelete {
  std::vector<std::uint64_t> ids;
};
struct CmdCrop {
  Eigen::Vector3f lo, hi;
};
struct CmdResetTraj {
  int image;
};
struct CmdUndoDelete {};
using Command = std::variant<CmdStart, CmdPause, CmdResume, CmdStep, CmdStop, CmdSet, CmdDelete, CmdCrop, CmdResetTraj,
                             CmdUndoDelete>;
}  // namespace

class TrainerImpl {
 public:
  TrainerImpl(TrainConfig cfg, std::optional<TrainDataset> ds) : config_(std::move(cfg)), dataset_(std::move(ds)) {
    publish(std::make_shared<Snapshot>());
    thread_ = std::thread([this] { run(); });
  }
  ~TrainerImpl() {
    push(CmdStop{});
    {
      std::lock_guard lk(mu_);
      quit_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  void push(Command c) {
    {
      std::lock_guard lk(mu_);
      queue_.push_back(std::move(c));
    }
    cv_.notify_all();
  }
  std::shared_ptr<const Snapshot> snapshot() const {
    std::lock_guard lk(snap_mu_);
    return snapshot_;
  }
  TrainerState state() const { return snapshot()->state; }
  void wait() {
    std::unique_lock lk(mu_);
    done_cv_.wait(lk, [&] { return finished_; });
  }

 private:
  void publish(std::shared_ptr<Snapshot> s) {
    std::lock_guard lk(snap_mu_);
    s->version = ++version_;
    snapshot_ = std::move(s);
  }
  void publish_session(bool with_gaussians) {
    auto s = session_->make_snapshot(state_, with_gaussians || !last_gaussians_);
    if (!with_gaussians && last_gaussians_) s->gaussians = last_gaussians_, s->gaussians_version = last_gv_;
    last_gaussians_ = s->gaussians;
    last_gv_ = s->gaussians_version;
    publish(s);
  }
  void fail(const std::string& msg) {
    state_ = TrainerState::kError;
    auto s = session_ ? session_->make_snapshot(state_, true) : std::make_shared<Snapshot>();
    s->state = state_;
    s->error_message = msg;
    publish(s);
  }

  // Applies queued commands; returns false when the loop should end.
  bool apply_commands() {
    std::deque<Command> cmds;
    {
      std::lock_guard lk(mu_);
      cmds.swap(queue_);
    }
    for (auto& c : cmds) {
      if (std::holds_alternative<CmdStart>(c) || std::holds_alternative<CmdResume>(c)) {
        if (state_ == TrainerState::kReady || state_ == TrainerState::kPaused)
          state_ = TrainerState::kRunning, steps_left_ = -1;
      } else if (std::holds_alternative<CmdPause>(c)) {
        if (state_ == TrainerState::kRunning) state_ = TrainerState::kPaused;
      } else if (auto* s = std::get_if<CmdStep>(&c)) {
        if (state_ == TrainerState::kReady || state_ == TrainerState::kPaused)
          state_ = TrainerState::kRunning, steps_left_ = s->n;
      } else if (std::holds_alternative<CmdStop>(c)) {
        if (state_ != TrainerState::kCompleted && state_ != TrainerState::kError) state_ = TrainerState::kStopping;
      } else if (auto* s = std::get_if<CmdSet>(&c)) {
        try {
          session_->set_parameter(s->name, s->value);
          republish_ = true;
        } catch (const std::exception&) {
        }
      } else if (auto* d = std::get_if<CmdDelete>(&c)) {
        session_->delete_gaussians(d->ids), edited_ = true;
      } else if (auto* d = std::get_if<CmdCrop>(&c)) {
        session_->crop_gaussians(d->lo, d->hi), edited_ = true;
      } else if (std::holds_alternative<CmdUndoDelete>(c)) {
        if (session_->undo_delete() > 0) edited_ = true;
      } else if (auto* r = std::get_if<CmdResetTraj>(&c)) {
        session_->reset_trajectory(r->image), edited_ = true;
      }
    }
    return true;
  }

  void run() {
    try {
      session_ = dataset_ ? std::make_unique<TrainingSession>(config_, std::move(*dataset_))
                          : std::make_unique<TrainingSession>(config_);
      dataset_.reset();
      if (!config_.out.empty()) outputs_ = std::make_unique<RunOutputs>(config_.out, *session_);
    } catch (const std::exception& e) {
      session_.reset();
      fail(e.what());
      finish();
      return;
    }
    state_ = session_->finished() ? TrainerState::kCompleted : TrainerState::kReady;
    publish_session(true);
    try {
      while (true) {
        const TrainerState before = state_;
        apply_commands();
        // A pause (or resume) changes no parameter, but the UI reads the state from the
        // snapshot: without this it shows "running" for a paused trainer until the next iteration.
        if (edited_ || republish_ || state_ != before) publish_session(edited_), edited_ = false, republish_ = false;
        // A resumed run whose checkpoint is already final (killed while writing its outputs)
        // has nothing to wait for: it goes straight to writing the outputs again.
        if (state_ == TrainerState::kStopping || state_ == TrainerState::kCompleted ||
            (state_ == TrainerState::kRunning && session_->finished()))
          break;
        if (state_ != TrainerState::kRunning) {
          std::unique_lock lk(mu_);
          if (quit_ && queue_.empty()) break;
          cv_.wait(lk, [&] { return !queue_.empty() || quit_; });
          continue;
        }
        session_->run_iteration();
        if (outputs_) outputs_->after_iteration(*session_);
        if (steps_left_ > 0 && --steps_left_ == 0) state_ = TrainerState::kPaused;
        const int it = session_->iteration();
        if (it % std::max(1, config_.publish_every) == 0 || state_ == TrainerState::kPaused) publish_session(true);
      }
      state_ = TrainerState::kStopping;
      publish_session(true);
      if (outputs_) outputs_->finish(*session_);
      state_ = TrainerState::kCompleted;
      publish_session(true);
    } catch (const std::exception& e) {
      fail(e.what());
    }
    finish();
  }
  void finish() {
    std::lock_guard lk(mu_);
    finished_ = true;
    done_cv_.notify_all();
  }

  TrainConfig config_;
  bool republish_ = false;  // a setting changed: publish so the UI shows it
  std::optional<TrainDataset> dataset_;
  std::unique_ptr<TrainingSession> session_;
  std::unique_ptr<RunOutputs> outputs_;
  TrainerState state_ = TrainerState::kIdle;
  int steps_left_ = -1;
  bool edited_ = false;
  std::shared_ptr<const render::Gaussians> last_gaussians_;
  std::uint64_t last_gv_ = 0;

  std::mutex mu_;
  std::condition_variable cv_, done_cv_;
  std::deque<Command> queue_;
  bool quit_ = false;
  bool finished_ = false;

  mutable std::mutex snap_mu_;
  std::shared_ptr<const Snapshot> snapshot_;
  std::uint64_t version_ = 0;
  std::thread thread_;
};

Trainer::Trainer(TrainConfig config) : impl_(std::make_unique<TrainerImpl>(std::move(config), std::nullopt)) {}
Trainer::Trainer(TrainConfig config, TrainDataset dataset)
    : impl_(std::make_unique<TrainerImpl>(std::move(config), std::move(dataset))) {}
Trainer::~Trainer() = default;
void Trainer::start() { impl_->push(CmdStart{}); }
void Trainer::pause() { impl_->push(CmdPause{}); }
void Trainer::resume() { impl_->push(CmdResume{}); }
void Trainer::step(int n) { impl_->push(CmdStep{std::max(1, n)}); }
void Trainer::stop() { impl_->push(CmdStop{}); }
void Trainer::set_parameter(const std::string& name, double value) { impl_->push(CmdSet{name, value}); }
void Trainer::delete_gaussians(std::vector<std::uint64_t> ids) { impl_->push(CmdDelete{std::move(ids)}); }
void Trainer::undo_delete() { impl_->push(CmdUndoDelete{}); }
void Trainer::crop_gaussians(Eigen::Vector3f lo, Eigen::Vector3f hi) { impl_->push(CmdCrop{lo, hi}); }
void Trainer::reset_trajectory(int image) { impl_->push(CmdResetTraj{image}); }
bool Trainer::can_start() const {
  auto s = impl_->state();
  return s == TrainerState::kReady || s == TrainerState::kPaused;
}
bool Trainer::can_pause() const { return impl_->state() == TrainerState::kRunning; }
std::shared_ptr<const Snapshot> Trainer::snapshot() const { return impl_->snapshot(); }
void Trainer::wait() { impl_->wait(); }

}  // namespace prism3d::train
