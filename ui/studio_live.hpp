#pragma once
// The studio during a live training run, headless: starts the source's trainer, renders studio
// frames into an offscreen target while it trains (timing each), and keeps the frame drawn once
// the snapshot reaches a chosen iteration. For `prism3d screenshot --live-train` and frame stats.
#include <memory>
#include <vector>

#include "core/io/image.hpp"
#include "core/train/snapshot.hpp"
#include "ui/scene/scene_source.hpp"

namespace prism3d::ui {

struct LiveCaptureOptions {
  int width = 1280, height = 800;
  int until_iteration = 200;  // capture the first frame whose snapshot is at or past this
  int selected_image = 0;
  float u = 0.5f;
  double timeout_s = 900;  // give up (throw) when training has not got there by then
};

struct LiveCapture {
  io::Image image;
  int iteration = 0;
  train::TrainerState state = train::TrainerState::kIdle;
  size_t gaussians = 0;
  int viewport_width = 0, viewport_height = 0;
  // Per frame, only for frames drawn while the trainer was running.
  std::vector<double> frame_ms;     // whole studio frame (ImGui + viewport + strip), glFinish'ed
  std::vector<double> viewport_ms;  // the viewport's render alone
};

// Needs a current GL context and a trainable source; the trainer is stopped on return.
// Throws prism3d::Error when the trainer fails or the timeout passes.
LiveCapture render_studio_live(std::shared_ptr<SceneSource> source, const LiveCaptureOptions& options);

}  // namespace prism3d::ui
