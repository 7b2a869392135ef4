#pragma once
// The studio's side panels; each draws its content inside the window the studio opened and
// talks to the scene only through SceneSource commands.
#include <map>
#include <string>
#include <vector>

#include "core/train/snapshot.hpp"
#include "ui/scene/scene_source.hpp"
#include "ui/studio_state.hpp"

namespace prism3d::ui {

class Viewport;
class FlythroughJob;

// Width for an ImGui PlotLines/PlotHistogram frame that leaves label_room pixels for its label:
// ImGui 1.86 plots take their size literally, so ImVec2(-1, h) gives an empty frame.
// label_room is in unscaled pixels (times ui_scale()).
float plot_width(float label_room);
// The studio's size factor: the font size over ImGui's default 13 px (ImGuiLayer::set_scale).
float ui_scale();
// Records the last ImGui item's rectangle as state.widget_rects[name].
void remember_item_rect(StudioState& state, const char* name);

void draw_training_panel(SceneSource& source, const train::Snapshot& snap, StudioState& state);
void draw_scene_panel(const train::Snapshot& snap, StudioState& state, Viewport& viewport);
void draw_edit_panel(SceneSource& source, const train::Snapshot& snap, StudioState& state);
void draw_export_panel(const train::Snapshot& snap, StudioState& state, Viewport& viewport);
// The fly-through video: add keyframes / record the viewport, then render them on job's thread.
void draw_video_panel(const train::Snapshot& snap, StudioState& state, Viewport& viewport, FlythroughJob& job);
// The clock the viewport recording is sampled on (seconds, monotonic).
double studio_clock_s();
// The Images panel: one row per view (loss; deblurred PSNR / SSIM once the run has them), sorted
// by the column the user clicked (by PSNR, worst first, when there are scores).
void draw_loss_table(const train::Snapshot& snap, const std::map<std::string, ViewScore>& scores, StudioState& state);

// The Images panel's column keys, and the order it lists the views in for one of them (views
// without a score last; ties in view order).
enum class ImageSort { kIndex, kName, kLoss, kPsnr, kSsim };
std::vector<int> image_order(const train::Snapshot& snap, const std::map<std::string, ViewScore>& scores, ImageSort key,
                             bool ascending);

}  // namespace prism3d::ui
