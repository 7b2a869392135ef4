#pragma once
// Robust initialization (camera poses, intrinsics, coloured sparse points) of a scene folder:
// the builtin dense-flow SfM that survives heavy blur, a COLMAP 3.8 CLI run as the baseline, or
// a user model (VGGSfM/COLMAP) imported and rescaled to the images; from the blurry images or
// (PRISM3D-E) from EDI images of the events. Used by `prism3d init` and by the trainer's `--init`.
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"
#include "core/math/camera_models.hpp"
#include "core/sfm/init_options.hpp"
#include "core/sfm/sfm_state.hpp"

namespace prism3d::sfm {

struct InitStats {
  std::string method;
  int total_images = 0;
  int registered_images = 0;
  size_t points = 0;
  double mean_reprojection_error_px = 0;  // full resolution
  double focal_px = 0;                    // estimated focal (full resolution)
  int tracks = 0;                         // builtin: dense tracks kept
  int feature_tracks = 0;                 // builtin: SIFT tracks added
  double mean_fb_error_px = 0;            // builtin: at working resolution
  int working_side_px = 0;                // builtin: longest side of the working images kept
  double presmooth_px = 0;                // builtin: low-pass sigma of the model kept (working px)
  bool fine_refit = false;                // builtin: the model was refit with full-resolution flow tracks
  bool blur_paths = false;                // builtin: its flow ran between blur-equalised pairs
  bool wide_steps = false;                // builtin: the sequence's views are far apart (an orbit's wide steps)
  bool neighbours_only = false;           // builtin: ... and the model kept paired only neighbouring views
  double edi_median_c = 0;                // initialize_from_events: median EDI contrast threshold (0: none)
  std::vector<std::pair<std::string, double>> timings;  // stage -> seconds
  double seconds = 0;
};

struct InitResult {
  io::ColmapModel model;  // registered images only; image ids = 1 + index in name order
  InitStats stats;
};

// Runs options.method on SCENE (a scene folder with images/, or a plain folder of images).
// Throws prism3d::Error on bad options (InitOptions::Check) or when no model can be made.
InitResult initialize(const std::filesystem::path& scene, const InitOptions& options);

// PRISM3D-E: the EDI pseudo-sharp images of SCENE's events written to options.events.edi_dir (a
// scene copy, never inside SCENE; empty: a fresh temporary folder), then options.method (builtin
// or colmap) on that copy. The model names the images of SCENE/images, so it initialises training
// on the blurry images directly. Throws prism3d::Error for --method import or a scene without events.
InitResult initialize_from_events(const std::filesystem::path& scene, const InitOptions& options);

// The builtin SfM on images already in memory (names in view order), e.g. for tests.
InitResult initialize_builtin(const std::vector<io::Image>& images, const std::vector<std::string>& names,
                              const InitOptions& options);

// The images SCENE/images (or SCENE itself when it holds images directly), name order.
std::vector<std::filesystem::path> scene_image_paths(const std::filesystem::path& scene);

// The builtin SfM's flow tracks (its view graph and tracking options; with full_resolution_flow
// DIS runs down to full resolution, as for the fine refit) at the working resolution, for
// diagnostics: `prism3d bench tracks` holds them against GT poses.
struct BuiltinTracks {
  std::vector<SfmTrack> tracks;  // COLMAP pixel convention, working resolution
  int width = 0, height = 0;     // working resolution
  double sx = 1, sy = 1;         // full resolution = working * s
};
BuiltinTracks builtin_tracks(const std::vector<io::Image>& images, const InitOptions& options,
                             bool full_resolution_flow);
// The SIFT feature tracks (weighted) the builtin SfM adds to its flow tracks, same working resolution.
BuiltinTracks builtin_feature_tracks(const std::vector<io::Image>& images, const InitOptions& options);

}  // namespace prism3d::sfm
