// A run that writes its checkpoint (and log.csv) 1,000 times: no descriptor is leaked and no
// temporary file is left behind, and the last checkpoint is the last iteration's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "core/train/checkpoint.hpp"
#include "core/train/run_outputs.hpp"
#include "core/train/training_session.hpp"
#include "session_test_util.hpp"

namespace fs = std::filesystem;
using namespace prism3d::train;

namespace {

std::size_t open_descriptors() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

TEST(CheckpointSoak, AThousandCheckpointsLeakNoDescriptorAndNoTemporary) {
  // /dev/shm where there is one: the test is about what the writer leaves, not about disk speed.
  const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  const fs::path dir = base / ("prism3d_soak_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  auto cfg = fixtures::tiny_config();
  cfg.iterations = 1001;
  cfg.checkpoint_every = 1;
  TrainingSession s(cfg, fixtures::make_tiny_dataset(2, 24, 16));
  RunOutputs out(dir, s);
  const std::size_t fds = open_descriptors();
  for (int i = 0; i < 1000; ++i) {
    s.run_iteration();
    out.after_iteration(s);  // writes checkpoint.p3d and log.csv every iteration
  }
  EXPECT_EQ(open_descriptors(), fds);
  int temps = 0, files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    ++files;
    temps += e.path().filename().string().find(".tmp.") != std::string::npos;
  }
  EXPECT_EQ(temps, 0);
  EXPECT_EQ(read_checkpoint(dir / "checkpoint.p3d").get_i64("state").at(0), 1000);
  std::printf("[ soak ] 1000 checkpoints: %zu descriptors open before and %zu after, %d files, %d temporaries\n", fds,
              open_descriptors(), files, temps);
  fs::remove_all(dir);
}

}  // namespace
