#pragma once
// What the user has chosen in the studio (selection, scrubber, render mode, edits in progress):
// UI-only state, never shared with the trainer.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/render/gaussians.hpp"
#include "ui/render/splat_renderer.hpp"
#include "ui/scene/camera_path.hpp"

namespace prism3d::ui {

struct CropBox {
  bool enabled = false;
  Eigen::Vector3f min = Eigen::Vector3f::Constant(-1);
  Eigen::Vector3f max = Eigen::Vector3f::Constant(1);
};

// Screen rectangle of a widget (pixels, top-left origin), for scripted input tests.
struct WidgetRect {
  float x = 0, y = 0, w = 0, h = 0;
  bool operator==(const WidgetRect& o) const { return x == o.x && y == o.y && w == o.w && h == o.h; }
};

struct StudioState {
  int selected_image = -1;
  float u = 0.5f;  // exposure time of the scrubber
  bool playing = false;
  bool look_through = false;
  SplatStyle style;
  bool show_splats = true, show_points = true, show_frusta = true, show_paths = true;

  CropBox crop;                         // non-destructive: hides in the viewport, applied on export
  std::vector<CropBox> crop_undo;       // previous boxes (Undo restores the last)
  float select_max_opacity = 0.0f;      // select Gaussians with opacity below ...
  float select_min_log10_scale = 3.0f;  // ... or largest scale above 10^x
  // The selection: a mask over the Gaussians it was made on (a snapshot's, kept alive here). While
  // training runs, later snapshots hold other rows; carry_selection (ui/scene/box_select.hpp)
  // finds the same Gaussians there by id, and a delete sends their ids.
  std::vector<std::uint8_t> selected;  // [selected_on->size()] 1 = selected
  std::shared_ptr<const render::Gaussians> selected_on;
  bool hide_selected = true;
  std::uint64_t edit_serial = 0;  // bumped on every crop/selection change (viewport mask refresh)

  std::string export_path = "export.ply";
  std::string screenshot_path = "screenshot.png";
  std::string deblurred_dir = "deblurred";
  std::string tum_path = "trajectories.tum";
  std::string status;  // last message (export done, errors)

  // The fly-through video of the Export panel: the path, and how it is rendered.
  CameraPath camera_path;
  int path_frames = 120;                       // video frames through the keyframes (a recording has its own)
  int video_width = 1280, video_height = 720;  // rounded down to even for a video file
  int video_fps = 24;                          // also the recording's sampling rate
  std::string video_path = "flythrough.mp4";

  std::vector<int> image_order;  // the views in the order the Images panel listed them last frame

  bool refresh_strip = false;   // recompute the exposure strip on the next frame (then cleared)
  bool quit_requested = false;  // Escape: the window loop closes
  // Where the main controls were drawn last frame ("start", "pause", "step", "stop",
  // "u_slider", "play"): `view --state-log` writes them so xdotool tests can click them.
  std::map<std::string, WidgetRect> widget_rects;
};

}  // namespace prism3d::ui
