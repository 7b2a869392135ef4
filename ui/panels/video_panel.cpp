// The Export panel's fly-through video: keyframes or a recording of the viewport, rendered on a
// background thread with a progress bar (docs/cli.md, `view`).
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstring>

#include "ui/panels/panels.hpp"
#include "ui/studio_export.hpp"
#include "ui/views/viewport.hpp"

namespace prism3d::ui {

double studio_clock_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void draw_video_panel(const train::Snapshot& snap, StudioState& state, Viewport& viewport, FlythroughJob& job) {
  CameraPath& path = state.camera_path;
  const render::Camera here =
      viewport.current_camera(snap, state, std::max(2, viewport.width()), std::max(2, viewport.height()));
  ImGui::BeginDisabled(path.recording());
  if (ImGui::Button("Add keyframe")) path.add_keyframe(here);
  ImGui::EndDisabled();
  remember_item_rect(state, "path_keyframe");
  ImGui::SameLine();
  if (!path.recording()) {
    if (ImGui::Button("Record")) path.start_recording(studio_clock_s(), state.video_fps);
  } else if (ImGui::Button("Stop")) {
    path.stop_recording();
  }
  remember_item_rect(state, "path_record");
  ImGui::SameLine();
  if (ImGui::Button("Clear path")) path.clear();

  const int n = path.frame_count(state.path_frames);
  const double seconds = double(n) / std::max(1, state.video_fps);
  if (path.kind() == CameraPath::Kind::kRecording)
    ImGui::Text("%s %d frames (%.1f s)", path.recording() ? "recording:" : "recorded", n, seconds);
  else
    ImGui::Text("%zu keyframes%s", path.keys().size(), path.keys().size() < 2 ? " (add two or more)" : "");
  ImGui::BeginDisabled(path.kind() == CameraPath::Kind::kRecording);
  ImGui::InputInt("frames", &state.path_frames);
  ImGui::EndDisabled();
  state.path_frames = std::clamp(state.path_frames, 2, 100000);
  int size[2] = {state.video_width, state.video_height};
  if (ImGui::InputInt2("size", size)) {
    state.video_width = std::clamp(size[0], 2, 8192);
    state.video_height = std::clamp(size[1], 2, 8192);
  }
  ImGui::BeginDisabled(path.recording());
  ImGui::InputInt("fps", &state.video_fps);
  ImGui::EndDisabled();
  state.video_fps = std::clamp(state.video_fps, 1, 240);
  char buf[512];
  std::strncpy(buf, state.video_path.c_str(), sizeof buf - 1);
  buf[sizeof buf - 1] = '\0';
  if (ImGui::InputText("video", buf, sizeof buf)) state.video_path = buf;

  if (job.running()) {
    const int total = std::max(1, job.frames_total());
    char label[64];
    std::snprintf(label, sizeof label, "%d / %d frames", job.frames_done(), total);
    ImGui::ProgressBar(float(job.frames_done()) / float(total), ImVec2(plot_width(60), 0), label);
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) job.cancel();
  } else {
    ImGui::BeginDisabled(n == 0 || path.recording() || !snap.gaussians);
    if (ImGui::Button("Render video")) {
      try {
        start_flythrough_video(snap, state, job);
      } catch (const std::exception& e) {
        state.status = e.what();
      }
    }
    ImGui::EndDisabled();
    remember_item_rect(state, "path_render");
    const std::string msg = job.message();
    if (!msg.empty()) ImGui::TextWrapped("%s", msg.c_str());
  }
}

}  // namespace prism3d::ui
