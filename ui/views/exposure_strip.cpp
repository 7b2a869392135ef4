#include "ui/views/exposure_strip.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "ui/headless.hpp"
#include "ui/panels/panels.hpp"
#include "ui/render/projection.hpp"
#include "ui/scene/exposure_pose.hpp"
#include "ui/studio_export.hpp"

namespace prism3d::ui {
namespace fs = std::filesystem;
namespace {

std::optional<io::Image> load_resized(const fs::path& file, int w, int h) {
  if (file.empty() || !fs::exists(file)) return std::nullopt;
  try {
    io::Image src = io::read_image(file);
    cv::Mat m(src.height, src.width, CV_32FC3, src.data.data()), out;
    cv::resize(m, out, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    io::Image img;
    img.width = w;
    img.height = h;
    img.data.assign(out.ptr<float>(), out.ptr<float>() + size_t(w) * h * 3);
    return img;
  } catch (const Error&) {
    return std::nullopt;
  }
}

io::Image heatmap(const io::Image& a, const io::Image& b, double& mean) {
  io::Image e;
  e.width = a.width;
  e.height = a.height;
  e.data.resize(a.data.size());
  double sum = 0;
  for (size_t i = 0; i < a.data.size() / 3; ++i) {
    double d = 0;
    for (int c = 0; c < 3; ++c) d += std::abs(double(a.data[3 * i + c]) - b.data[3 * i + c]);
    d /= 3;
    sum += d;
    const float t = float(std::clamp(d * 5.0, 0.0, 1.0));  // 0.2 error saturates
    e.data[3 * i] = std::clamp(1.5f - std::abs(4 * t - 3), 0.f, 1.f);
    e.data[3 * i + 1] = std::clamp(1.5f - std::abs(4 * t - 2), 0.f, 1.f);
    e.data[3 * i + 2] = std::clamp(1.5f - std::abs(4 * t - 1), 0.f, 1.f);
  }
  mean = a.data.empty() ? 0 : sum / (a.data.size() / 3);
  return e;
}

}  // namespace

StripImages compute_strip(const train::Snapshot& snap, int image, float u, const fs::path& scene_dir, int max_width,
                          const fs::path& run_dir) {
  StripImages out;
  if (image < 0 || image >= int(snap.trajectories.size()) || !snap.gaussians) return out;
  const auto& tr = snap.trajectories[image];
  render::Camera k = snap.intrinsics;
  if (k.width <= 0) {
    k.width = 4 * max_width / 4;
    k.height = 3 * max_width / 4;
    k.fx = k.fy = k.width;
    k.cx = k.width / 2.0;
    k.cy = k.height / 2.0;
  }
  const double s = std::min(1.0, double(max_width) / k.width);
  const int w = std::max(8, int(std::lround(k.width * s))), h = std::max(8, int(std::lround(k.height * s)));
  render::Camera ks = k;
  ks.width = w;
  ks.height = h;
  ks.fx *= double(w) / k.width;
  ks.fy *= double(h) / k.height;
  ks.cx *= double(w) / k.width;
  ks.cy *= double(h) / k.height;
  out.sharp = render_sharp_view(*snap.gaussians, snap.sh_degree, camera_from_pose(pose_at(tr, u), ks));
  if (!tr.virtual_poses.empty()) {
    io::Image mean;
    mean.width = w;
    mean.height = h;
    mean.data.assign(size_t(w) * h * 3, 0.0f);
    for (const auto& p : tr.virtual_poses) {
      const io::Image r = render_sharp_view(*snap.gaussians, snap.sh_degree, camera_from_pose(p, ks));
      for (size_t i = 0; i < mean.data.size(); ++i) mean.data[i] += r.data[i];
    }
    for (float& v : mean.data) v /= float(tr.virtual_poses.size());
    out.reblurred = std::move(mean);
  }
  if (!scene_dir.empty()) {
    out.blurry = load_resized(scene_dir / "images" / tr.name, w, h);
    out.gt = load_resized(scene_dir / "gt" / "sharp" / tr.name, w, h);
  }
  if (!run_dir.empty()) out.edi = load_resized(run_dir / "edi" / "images" / tr.name, w, h);
  if (out.blurry && out.reblurred) out.error = heatmap(*out.reblurred, *out.blurry, out.error_mean);
  return out;
}

void ExposureStrip::draw(const train::Snapshot& snap, StudioState& state, const fs::path& scene_dir,
                         const fs::path& run_dir) {
  const int n_images = int(snap.trajectories.size());
  if (n_images == 0) {
    ImGui::TextDisabled("No training views in this scene: open a run or a scene folder to scrub exposures.");
    return;
  }
  if (state.selected_image < 0 || state.selected_image >= n_images) state.selected_image = 0;
  const auto& tr = snap.trajectories[state.selected_image];
  ImGui::Text("%s", tr.name.c_str());
  ImGui::SameLine();
  if (ImGui::Button(state.playing ? "Pause##scrub" : "Play##scrub")) state.playing = !state.playing;
  remember_item_rect(state, "play");
  ImGui::SameLine();
  const float slider_width = std::max(80.0f * ui_scale(), ImGui::GetContentRegionAvail().x - 140.0f * ui_scale());
  ImGui::SetNextItemWidth(slider_width);
  ImGui::SliderFloat("u (exposure time)", &state.u, 0.0f, 1.0f, "%.3f");
  remember_item_rect(state, "u_slider");
  state.widget_rects["u_slider"].w = slider_width;  // the item rect includes the label; clicks there do nothing
  ImGui::Checkbox("look through", &state.look_through);
  ImGui::SameLine();
  ImGui::Checkbox("auto refresh", &auto_refresh_);
  ImGui::SameLine();
  const bool refresh = ImGui::Button("Refresh") || state.refresh_strip;
  state.refresh_strip = false;
  if (state.playing) state.u = std::fmod(state.u + 0.25f * ImGui::GetIO().DeltaTime, 1.0f);

  const double now = ImGui::GetTime();
  const bool changed =
      cached_image_ != state.selected_image || cached_u_ != state.u || cached_version_ != snap.gaussians_version;
  // On demand, never more than twice a second: the CPU renders n+1 views.
  if (refresh || (changed && auto_refresh_ && now - last_compute_time_ > 0.5) || cached_image_ == -2) {
    const StripImages s = compute_strip(snap, state.selected_image, state.u, scene_dir, 200, run_dir);
    const std::optional<io::Image>* imgs[kImages] = {&s.blurry, &s.edi, &s.reblurred, &s.sharp, &s.gt, &s.error};
    for (int i = 0; i < kImages; ++i) {
      have_[i] = imgs[i]->has_value();
      if (have_[i]) tex_[i].upload(**imgs[i]);
    }
    error_mean_ = s.error_mean;
    cached_image_ = state.selected_image;
    cached_u_ = state.u;
    cached_version_ = snap.gaussians_version;
    last_compute_time_ = now;
  }
  static const char* kTitles[kImages] = {"input", "EDI (events)", "re-blurred", "sharp at u", "GT sharp", "error"};
  // The EDI column is there only for runs that made EDI images (train --events): other runs keep
  // five columns.
  const int columns = have_[1] ? kImages : kImages - 1;
  const float avail = ImGui::GetContentRegionAvail().x;
  const float rows_left = ImGui::GetContentRegionAvail().y - 2.5f * ImGui::GetTextLineHeightWithSpacing();
  const float cell =
      std::max(40.0f * ui_scale(),
               std::min((avail - (columns - 1) * ImGui::GetStyle().ItemSpacing.x) / float(columns), rows_left / 0.75f));
  for (int i = 0, shown = 0; i < kImages; ++i) {
    if (i == 1 && !have_[1]) continue;
    if (shown++) ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::TextUnformatted(kTitles[i]);
    if (have_[i]) {
      const float hgt = cell * tex_[i].height() / float(std::max(1, tex_[i].width()));
      ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(tex_[i].id())), ImVec2(cell, hgt));
    } else {
      ImGui::Dummy(ImVec2(cell, cell * 0.6f));
      ImGui::SameLine(0, 0);
      ImGui::TextDisabled("n/a");
    }
    ImGui::EndGroup();
  }
  if (have_[5]) ImGui::Text("mean abs error %.4f", error_mean_);
}

}  // namespace prism3d::ui
