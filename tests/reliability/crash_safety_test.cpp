// Crash safety end to end: a real `prism3d train` child is killed with SIGKILL at random moments,
// several times; after every kill each file of the run folder must parse (never torn), and
// `--resume` must carry the run to the end with the same result as an uninterrupted run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <chrono>
#include <random>
#include <sstream>
#include <thread>

#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"
#include "core/io/json.hpp"
#include "core/io/ply.hpp"
#include "core/train/checkpoint.hpp"
#include "tests/reliability/reliability_util.hpp"
#include "tests/reliability/run_folder_check.hpp"

namespace prism3d::reliability {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::string> train_args(const fs::path& scene, const fs::path& run, int iters) {
  return {"train",
          scene.string(),
          "--out",
          run.string(),
          "--init",
          "import",
          "--iters",
          std::to_string(iters),
          "--downsample",
          "1",
          "--virtual-views",
          "3",
          "--control-points",
          "3",
          "--threads",
          "1",
          "--seed",
          "3",
          "--cap-max",
          "400",
          "--bg",
          "black",
          "--checkpoint-every",
          "4",
          "--nvs-pose-steps",
          "0",
          "--quiet"};
}

// Last row of log.csv as (iteration, psnr_blur).
std::pair<int, double> last_log_row(const fs::path& run) {
  std::istringstream in(read_text(run / "log.csv"));
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  int it = 0;
  double loss = 0, psnr = 0;
  std::sscanf(last.c_str(), "%d,%lf,%lf", &it, &loss, &psnr);
  return {it, psnr};
}

TEST(CrashSafety, KillNineAtRandomMomentsNeverTearsTheRunAndResumeFinishes) {
  ASSERT_TRUE(fs::exists(prism3d_exe())) << prism3d_exe() << " is not built";
  Scratch s;
  make_tiny_scene(s / "scene");
  const int iters = 80;

  // Uninterrupted reference (also gives the time scale for the kill moments).
  const auto t0 = Clock::now();
  const auto ref = run_prism3d(train_args(s / "scene", s / "ref", iters), s / "ref.log");
  const double ref_s = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  check_run_folder(s / "ref");

  std::mt19937 rng(12345);
  const fs::path run = s / "run";
  pid_t pid = spawn_prism3d(train_args(s / "scene", run, iters), s / "run0.log");
  std::int64_t last_iteration = -1;
  int kills = 0, resumes = 0;
  const int rounds = 5;
  for (int round = 0; round < rounds; ++round) {
    if (round == 0) {
      // Once during start-up (scene loading, first outputs).
      std::uniform_real_distribution<double> when(0.05 * ref_s, 0.4 * ref_s);
      std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    } else {
      // Then while training: after the child has written a new checkpoint, at a random moment
      // within the next few checkpoint periods (often in the middle of the next write).
      std::error_code ec;
      const auto old_time = fs::last_write_time(run / "checkpoint.p3d", ec);
      const auto deadline = Clock::now() + std::chrono::seconds(30);
      while (Clock::now() < deadline) {
        std::error_code ec2;
        const auto t = fs::last_write_time(run / "checkpoint.p3d", ec2);
        if (!ec2 && (ec || t != old_time)) break;
        siginfo_t info{};  // finished by itself? (WNOWAIT: leave it to wait_child to reap)
        if (::waitid(P_PID, pid, &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
      std::uniform_real_distribution<double> when(0.0, 0.04 * ref_s);
      std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    }
    ::kill(pid, SIGKILL);
    const auto r = wait_child(pid, s / "run.log");
    if (r.signal == SIGKILL) ++kills;
    SCOPED_TRACE("after kill " + std::to_string(round));
    const FolderCheck fc = check_run_folder(run);
    if (fc.checkpoint_iteration >= 0) {
      EXPECT_GE(fc.checkpoint_iteration, last_iteration) << "the checkpoint went back in time";
      last_iteration = fc.checkpoint_iteration;
    }
    std::vector<std::string> args;
    if (fs::exists(run / "checkpoint.p3d")) {
      args = {"train", "--resume", run.string(), "--quiet"};
      ++resumes;
    } else {
      args = train_args(s / "scene", run, iters);  // killed before the first checkpoint
    }
    pid = spawn_prism3d(args, s / ("run" + std::to_string(round + 1) + ".log"));
  }
  const auto fin = wait_child(pid, s / "run_final.log");
  ASSERT_EQ(fin.exit_code, 0) << fin.output;
  const FolderCheck fc = check_run_folder(run);
  EXPECT_EQ(fc.checkpoint_iteration, iters);
  // Every resume clears the temporaries of the killed writers, and the last run leaves none.
  EXPECT_EQ(fc.temp_files, 0);
  EXPECT_GE(kills, 3) << "most kills should land while the child runs";
  EXPECT_GE(resumes, 2);
  ASSERT_TRUE(fs::exists(run / "metrics.json"));
  ASSERT_TRUE(fs::exists(run / "point_cloud.ply"));

  // Same result as the uninterrupted run (resume is bit-exact by design; 0.1 dB is the spec).
  const auto [ref_it, ref_psnr] = last_log_row(s / "ref");
  const auto [run_it, run_psnr] = last_log_row(run);
  EXPECT_EQ(run_it, ref_it);
  EXPECT_NEAR(run_psnr, ref_psnr, 0.1);
  const auto ref_m = io::read_json_file(s / "ref" / "metrics.json");
  const auto run_m = io::read_json_file(run / "metrics.json");
  EXPECT_EQ(run_m.at("iterations").as_number(), ref_m.at("iterations").as_number());
  EXPECT_EQ(run_m.at("gaussians").as_number(), ref_m.at("gaussians").as_number());
  std::printf("[ crash ] reference run %.2f s; %d kills, %d resumes; final PSNR %.4f vs %.4f; %d leftover temp files\n",
              ref_s, kills, resumes, run_psnr, ref_psnr, fc.temp_files);
}

// A full disk while checkpointing (simulated with RLIMIT_FSIZE): a clear error naming the
// checkpoint, exit code 1, and the previous checkpoint still intact and resumable.
TEST(CrashSafety, DiskFullDuringCheckpointKeepsThePreviousOne) {
  ASSERT_TRUE(fs::exists(prism3d_exe())) << prism3d_exe() << " is not built";
  Scratch s;
  make_tiny_scene(s / "scene");
  const fs::path run = s / "run";
  const auto first = run_prism3d(train_args(s / "scene", run, 8), s / "a.log");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string before = read_text(run / "checkpoint.p3d");
  ASSERT_GT(before.size(), 20000u);
  // Resume with more iterations: config.json and sparse/ fit under the limit, the checkpoint does not.
  auto cfg = io::read_json_file(run / "config.json");
  cfg["iterations"] = 16;
  io::write_json_file(run / "config.json", cfg);
  const auto full = run_prism3d({"train", "--resume", run.string(), "--quiet"}, s / "b.log", 16000);
  EXPECT_EQ(full.signal, 0) << full.output;
  EXPECT_EQ(full.exit_code, 1) << full.output;
  EXPECT_NE(full.output.find("checkpoint.p3d"), std::string::npos) << full.output;
  EXPECT_NE(full.output.find("File too large"), std::string::npos) << full.output;
  EXPECT_EQ(read_text(run / "checkpoint.p3d"), before) << "the previous checkpoint was damaged";
  const FolderCheck fc = check_run_folder(run);
  EXPECT_EQ(fc.checkpoint_iteration, 8);
  const auto again = run_prism3d({"train", "--resume", run.string(), "--quiet"}, s / "c.log");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(check_run_folder(run).checkpoint_iteration, 16);
}

}  // namespace
}  // namespace prism3d::reliability
