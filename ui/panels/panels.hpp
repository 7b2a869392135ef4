#pragma once
// The studio's side panels; each draws its content inside the window the studio opened and
// talks to the scene only through SceneSource commands.
#include "core/train/snapshot.hpp"
#include "ui/scene/scene_source.hpp"
#include "ui/studio_state.hpp"

namespace prism3d::ui {

class Viewport;

void draw_training_panel(SceneSource& source, const train::Snapshot& snap, StudioState& state);
void draw_scene_panel(const train::Snapshot& snap, StudioState& state, Viewport& viewport);
void draw_edit_panel(SceneSource& source, const train::Snapshot& snap, StudioState& state);
void draw_export_panel(const train::Snapshot& snap, StudioState& state, Viewport& viewport);
void draw_loss_table(const train::Snapshot& snap, StudioState& state);

}  // namespace prism3d::ui
