// The trainer <-> studio hand-off under load: two threads (the studio's UI thread and, say, a
// script) drive one Trainer through its public API thousands of times while it trains a tiny
// scene: start / pause / resume / step / set a parameter / delete a selection / undo / crop /
// read snapshots. Every snapshot must be self-consistent, the trainer must end Completed, and
// under ThreadSanitizer (PRISM3D_SANITIZE=thread, run by scripts/test.sh) nothing may race.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <random>
#include <thread>

#include "core/render/gaussian_rows.hpp"
#include "core/train/trainer.hpp"
#include "tests/core/train/session_test_util.hpp"

using namespace prism3d;
using namespace prism3d::train;

namespace {

// Reads everything a studio frame reads, and checks the snapshot is one consistent state.
std::size_t read_snapshot(const Snapshot& s) {
  std::size_t touched = s.history.size() + s.trajectories.size();
  if (!s.gaussians) return touched;
  const render::Gaussians& g = *s.gaussians;
  EXPECT_EQ(g.means.size(), 3 * g.size());
  EXPECT_EQ(g.sh0.size(), 3 * g.size());
  EXPECT_TRUE(g.has_ids() || g.size() == 0);
  float sum = 0;
  for (float m : g.means) sum += m;
  for (const auto& t : s.trajectories) touched += t.virtual_poses.size() + t.knots.size();
  return touched + (sum == sum ? g.size() : 0);
}

// Waits (up to 5 ms) for the trainer to publish something new, so that commands and iterations
// interleave instead of the queue being flooded before the first iteration.
void let_it_run(const Trainer& t) {
  const std::uint64_t v = t.snapshot()->version;
  for (int k = 0; k < 50 && t.snapshot()->version == v; ++k)
    std::this_thread::sleep_for(std::chrono::microseconds(100));
}

// One driver: `commands` random commands, each followed by a snapshot read.
void drive(Trainer& t, unsigned seed, int commands, std::atomic<std::size_t>& reads) {
  std::mt19937 rng(seed);
  for (int k = 0; k < commands; ++k) {
    const auto snap = t.snapshot();
    switch (rng() % 12) {
      case 0: t.start(); break;
      case 1:
      case 2: t.resume(); break;
      case 3: t.pause(); break;
      case 4: t.step(1 + int(rng() % 3)); break;
      case 5: t.set_parameter("pose_lr", 1e-4 * (1 + rng() % 10)); break;
      case 6: t.set_parameter(rng() % 2 ? "virtual_views" : "sh_degree", double(1 + rng() % 3)); break;
      case 7:
        // Delete a Gaussian selected on this (possibly already old) snapshot.
        if (snap->gaussians && snap->gaussians->has_ids()) {
          const auto& ids = snap->gaussians->ids;
          t.delete_gaussians({ids[rng() % ids.size()]});
        }
        break;
      case 8:
      case 9: t.undo_delete(); break;
      case 10:
        // Removes the Gaussians left of x = -0.8 (the scene spans about -1.2 .. 1.2); undo puts them back.
        if (rng() % 4 == 0) t.crop_gaussians(Eigen::Vector3f(-0.8f, -50, -50), Eigen::Vector3f::Constant(50));
        break;
      case 11: (void)t.can_start(), (void)t.can_pause(); break;
    }
    reads += read_snapshot(*t.snapshot());
    if (k % 4 == 3) let_it_run(t);
  }
}

TEST(TrainerStress, TwoThreadsDriveTheTrainerThousandsOfTimes) {
  auto cfg = fixtures::tiny_config();
  cfg.iterations = 1000000;  // never finishes by itself: stop() ends it
  cfg.publish_every = 1;
  cfg.cap_max = 300;
  Trainer t(cfg, fixtures::make_tiny_dataset(2, 24, 16));
  std::atomic<std::size_t> reads{0};
  const int kCommands = 3000;
  std::thread a([&] { drive(t, 1, kCommands, reads); });
  std::thread b([&] { drive(t, 2, kCommands, reads); });
  a.join();
  b.join();
  const int iterations = t.snapshot()->iteration;
  t.stop();
  t.wait();
  const auto last = t.snapshot();
  EXPECT_EQ(last->state, TrainerState::kCompleted) << last->error_message;
  EXPECT_GT(reads.load(), 0u);
  read_snapshot(*last);
  std::printf("[ stress ] %d commands from 2 threads, %d iterations ran meanwhile, %zu Gaussians at the end\n",
              2 * kCommands, iterations, last->gaussians ? last->gaussians->size() : 0);
}

}  // namespace
