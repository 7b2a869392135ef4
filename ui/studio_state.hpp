#pragma once
// What the user has chosen in the studio (selection, scrubber, render mode, edits in progress):
// UI-only state, never shared with the trainer.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "ui/render/splat_renderer.hpp"

namespace prism3d::ui {

struct CropBox {
  bool enabled = false;
  Eigen::Vector3f min = Eigen::Vector3f::Constant(-1);
  Eigen::Vector3f max = Eigen::Vector3f::Constant(1);
};

struct StudioState {
  int selected_image = -1;
  float u = 0.5f;  // exposure time of the scrubber
  bool playing = false;
  bool look_through = false;
  SplatStyle style;
  bool show_splats = true, show_points = true, show_frusta = true, show_paths = true;

  CropBox crop;                    // non-destructive: hides in the viewport, applied on export
  std::vector<CropBox> crop_undo;  // previous boxes (Undo restores the last)
  float select_max_opacity = 0.0f;  // select Gaussians with opacity below ...
  float select_min_log10_scale = 3.0f;  // ... or largest scale above 10^x
  std::vector<std::uint8_t> selected;   // [N] 1 = selected (for the current gaussians_version)
  bool hide_selected = true;
  std::uint64_t edit_serial = 0;  // bumped on every crop/selection change (viewport mask refresh)

  std::string export_path = "export.ply";
  std::string screenshot_path = "screenshot.png";
  std::string status;  // last message (export done, errors)
};

}  // namespace prism3d::ui
