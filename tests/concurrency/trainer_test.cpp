#include "core/train/trainer.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "core/train/training_session.hpp"
#include "tests/core/train/session_test_util.hpp"

using namespace prism3d::train;

namespace {

// The newest snapshot once `done` holds for it; the last one seen at the deadline otherwise.
template <class Pred>
std::shared_ptr<const Snapshot> wait_until(Trainer& t, Pred done, int timeout_ms = 60000) {
  auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  auto snap = t.snapshot();
  while (!done(*snap) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    snap = t.snapshot();
  }
  return snap;
}

std::shared_ptr<const Snapshot> wait_for(Trainer& t, TrainerState s, int timeout_ms = 60000) {
  auto snap = wait_until(
      t, [s](const Snapshot& x) { return x.state == s; }, timeout_ms);
  return snap->state == s ? snap : nullptr;
}

TEST(Trainer, CommandsDriveTheStateMachine) {
  auto cfg = fixtures::tiny_config();
  cfg.iterations = 30;
  cfg.publish_every = 1;
  Trainer t(cfg, fixtures::make_tiny_dataset(2));
  auto ready = wait_for(t, TrainerState::kReady);
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->iteration, 0);
  ASSERT_TRUE(ready->gaussians);
  EXPECT_EQ(ready->trajectories.size(), 2u);
  EXPECT_EQ(ready->trajectories[0].virtual_poses.size(), 3u);
  EXPECT_TRUE(t.can_start());

  t.step(5);
  auto paused = wait_for(t, TrainerState::kPaused);
  ASSERT_TRUE(paused);
  EXPECT_EQ(paused->iteration, 5);
  EXPECT_GT(paused->version, ready->version);

  const size_t n = paused->gaussians->size();
  t.delete_gaussians({paused->gaussians->ids[0], paused->gaussians->ids[1]});
  t.step(1);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  auto after = wait_for(t, TrainerState::kPaused);
  ASSERT_TRUE(after);
  EXPECT_EQ(after->iteration, 6);
  EXPECT_EQ(after->gaussians->size(), n - 2);
  // A snapshot once handed out never changes.
  EXPECT_EQ(paused->gaussians->size(), n);

  t.resume();
  auto done = wait_for(t, TrainerState::kCompleted);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->iteration, 30);
  EXPECT_EQ(done->history.size(), 30u);
}

// The studio reads the state from snapshots only: a pause must publish one at once, even when
// snapshots otherwise come every many iterations (a paused trainer stayed "running" in the UI).
TEST(Trainer, PauseAndResumeArePublishedAtOnce) {
  auto cfg = fixtures::tiny_config();
  cfg.iterations = 1000000;
  cfg.publish_every = 1000000;
  Trainer t(cfg, fixtures::make_tiny_dataset(2));
  ASSERT_TRUE(wait_for(t, TrainerState::kReady));
  t.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  t.pause();
  auto paused = wait_for(t, TrainerState::kPaused, 20000);
  ASSERT_TRUE(paused) << "still " << to_string(t.snapshot()->state);
  EXPECT_GT(paused->iteration, 0);
  EXPECT_FALSE(t.can_pause());
  EXPECT_TRUE(t.can_start());
  // A setting changed while paused is published too (the studio's Settings show it).
  EXPECT_EQ(paused->settings.virtual_views, cfg.virtual_views);
  t.set_parameter("virtual_views", 5);
  t.set_parameter("no_such_setting", 1);  // ignored, the trainer goes on
  const auto set = wait_until(
      t, [](const Snapshot& x) { return x.settings.virtual_views == 5; }, 10000);
  ASSERT_EQ(set->settings.virtual_views, 5);
  EXPECT_EQ(set->state, TrainerState::kPaused);
  EXPECT_EQ(set->settings.traj, cfg.traj);
  t.resume();
  ASSERT_TRUE(wait_for(t, TrainerState::kRunning, 20000));
  t.stop();
}

TEST(Trainer, UndoDeletePutsTheDeletedGaussiansBack) {
  auto cfg = fixtures::tiny_config();
  cfg.iterations = 50;
  cfg.publish_every = 1;
  Trainer t(cfg, fixtures::make_tiny_dataset(2));
  auto ready = wait_for(t, TrainerState::kReady);
  ASSERT_TRUE(ready);
  const auto& g0 = *ready->gaussians;
  const size_t n = g0.size();
  ASSERT_GT(n, 4u);
  // Ids of the snapshot; a repeated id and one that names no Gaussian are ignored.
  t.delete_gaussians({g0.ids[1], g0.ids[3], g0.ids[3], g0.next_id + 5});
  t.step(1);
  auto deleted = wait_for(t, TrainerState::kPaused);
  ASSERT_TRUE(deleted);
  EXPECT_EQ(deleted->gaussians->size(), n - 2);
  EXPECT_EQ(deleted->undo_depth, 1);
  // Restored rows come back at the end, with the parameters they had when deleted (no
  // iteration ran in between: the undo is applied first, then one step).
  t.undo_delete();
  t.delete_gaussians({});
  const auto undone = wait_until(
      t, [n](const Snapshot& x) { return x.gaussians->size() == n; }, 2100);
  ASSERT_EQ(undone->gaussians->size(), n);
  EXPECT_EQ(undone->undo_depth, 0);
  EXPECT_EQ(undone->state, TrainerState::kPaused);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(undone->gaussians->means[3 * (n - 2) + k], g0.means[3 * 1 + k]);
    EXPECT_EQ(undone->gaussians->means[3 * (n - 1) + k], g0.means[3 * 3 + k]);
  }
  t.resume();
  auto done = wait_for(t, TrainerState::kCompleted);
  ASSERT_TRUE(done);
  EXPECT_GE(done->gaussians->size(), n);
}

TEST(Trainer, BadSceneEndsInErrorWithAMessage) {
  TrainConfig cfg;
  cfg.scene = "/nonexistent/scene";
  Trainer t(cfg);
  auto err = wait_for(t, TrainerState::kError);
  ASSERT_TRUE(err);
  EXPECT_NE(err->error_message.find("/nonexistent/scene"), std::string::npos) << err->error_message;
}

TEST(Trainer, StopEndsEarly) {
  auto cfg = fixtures::tiny_config();
  cfg.iterations = 100000;
  Trainer t(cfg, fixtures::make_tiny_dataset(1));
  ASSERT_TRUE(wait_for(t, TrainerState::kReady));
  t.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  t.stop();
  t.wait();
  auto s = t.snapshot();
  EXPECT_EQ(s->state, TrainerState::kCompleted);
  EXPECT_LT(s->iteration, 100000);
}

// Found by the kill -9 test: a run killed after its final checkpoint but before its outputs were
// complete resumed into Completed and then waited for a command forever.
TEST(Trainer, ResumingAFinishedRunCompletesInsteadOfWaiting) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("prism3d_trainer_done_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto cfg = fixtures::tiny_config();
  cfg.iterations = 4;
  {
    TrainingSession s(cfg, fixtures::make_tiny_dataset(1));
    for (int i = 0; i < 4; ++i) s.run_iteration();
    s.save_checkpoint(dir / "checkpoint.p3d");
  }
  cfg.resume = dir.string();
  Trainer t(cfg, fixtures::make_tiny_dataset(1));
  t.start();
  auto done = wait_for(t, TrainerState::kCompleted, 30000);
  ASSERT_TRUE(done) << "state " << to_string(t.snapshot()->state);
  EXPECT_EQ(done->iteration, 4);
  // wait() has no timeout: a watchdog turns a hang into a failure with a message.
  std::atomic<bool> returned{false};
  std::thread watchdog([&] {
    for (int i = 0; i < 600 && !returned; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!returned) {
      std::fprintf(stderr, "Trainer::wait() did not return within 30 s for a finished resumed run\n");
      std::abort();
    }
  });
  t.wait();
  returned = true;
  watchdog.join();
  fs::remove_all(dir);
}

}  // namespace
