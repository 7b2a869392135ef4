#pragma once
// The studio's side panels; each draws its content inside the window the studio opened and
// talks to the scene only through SceneSource commands.
#include "core/train/snapshot.hpp"
#include "ui/scene/scene_source.hpp"
#include "ui/studio_state.hpp"

namespace prism3d::ui {

class Viewport;

// Width for an ImGui PlotLines/PlotHistogram frame that leaves label_room pixels for its label:
// ImGui 1.86 plots take their size literally, so ImVec2(-1, h) gives an empty frame.
float plot_width(float label_room);
// Records the last ImGui item's rectangle as state.widget_rects[name].
void remember_item_rect(StudioState& state, const char* name);

void draw_training_panel(SceneSource& source, const train::Snapshot& snap, StudioState& state);
void draw_scene_panel(const train::Snapshot& snap, StudioState& state, Viewport& viewport);
void draw_edit_panel(SceneSource& source, const train::Snapshot& snap, StudioState& state);
void draw_export_panel(const train::Snapshot& snap, StudioState& state, Viewport& viewport);
void draw_loss_table(const train::Snapshot& snap, StudioState& state);

}  // namespace prism3d::ui
