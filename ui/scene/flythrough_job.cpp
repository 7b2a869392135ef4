#include "ui/scene/flythrough_job.hpp"

namespace prism3d::ui {

FlythroughJob::~FlythroughJob() {
  cancel();
  wait();
}

void FlythroughJob::cancel() { cancel_ = true; }

void FlythroughJob::wait() {
  if (thread_.joinable()) thread_.join();
}

std::string FlythroughJob::message() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return message_;
}

void FlythroughJob::start(std::shared_ptr<const render::Gaussians> gaussians, std::vector<render::Camera> cameras,
                          std::filesystem::path out, io::FlythroughRenderOptions options) {
  cancel();
  wait();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    message_.clear();
  }
  cancel_ = false;
  done_ = 0;
  total_ = int(cameras.size());
  running_ = true;
  thread_ = std::thread([this, g = std::move(gaussians), cams = std::move(cameras), out = std::move(out), options] {
    std::string msg;
    try {
      const io::VideoResult r = io::write_flythrough(
          *g, cams, out, options, [this](int k) { done_ = k; }, &cancel_);
      msg = r.video ? "wrote " + std::to_string(r.frames) + " frames (" + r.codec + ") to " + out.string()
                    : "wrote " + std::to_string(r.frames) + " PNG frames to " + r.frames_dir.string() +
                          (io::is_video_file(out) ? " (no video codec opened)" : "");
    } catch (const std::exception& e) {
      msg = e.what();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      message_ = msg;
    }
    running_ = false;
  });
}

}  // namespace prism3d::ui
