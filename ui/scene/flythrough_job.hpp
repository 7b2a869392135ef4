#pragma once
// A fly-through video rendered on a background thread, so the studio stays responsive: the
// Gaussians of one snapshot (immutable, shared), the path's cameras, and the output file.
#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/io/flythrough.hpp"

namespace prism3d::ui {

class FlythroughJob {
 public:
  FlythroughJob() = default;
  FlythroughJob(const FlythroughJob&) = delete;
  FlythroughJob& operator=(const FlythroughJob&) = delete;
  ~FlythroughJob();  // cancels a running job and waits for it

  // Starts rendering (a job still running is cancelled first).
  void start(std::shared_ptr<const render::Gaussians> gaussians, std::vector<render::Camera> cameras,
             std::filesystem::path out, io::FlythroughRenderOptions options);
  void cancel();
  void wait();
  bool running() const { return running_.load(); }
  int frames_done() const { return done_.load(); }
  int frames_total() const { return total_; }
  // The last finished job's one-line outcome ("wrote 72 frames (avc1) to x.mp4" or the error);
  // empty while running or before any job.
  std::string message() const;

 private:
  std::thread thread_;
  std::atomic<bool> running_{false}, cancel_{false};
  std::atomic<int> done_{0};
  int total_ = 0;
  mutable std::mutex mutex_;
  std::string message_;
};

}  // namespace prism3d::ui
