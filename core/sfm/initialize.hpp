#pragma once
// Robust initialization (camera poses, intrinsics, coloured sparse points) of a scene folder:
// the builtin dense-flow SfM that survives heavy blur, a COLMAP 3.8 CLI run as the baseline, or
// a user model (VGGSfM/COLMAP) imported and rescaled to the images. Used by `prism3d init` and
// by the trainer's `--init`.
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"
#include "core/math/camera_models.hpp"
#include "core/sfm/cross_blur.hpp"
#include "core/sfm/sfm_state.hpp"

namespace prism3d::sfm {

enum class InitMethod { kBuiltin, kColmap, kImport };
// What the builtin SfM redoes under heavy blur (see InitOptions::heavy_blur_error_px).
enum class HeavyPass { kBlurPaths, kPresmooth };
enum class ViewGraphMode { kSequential, kUnordered };

struct InitOptions {
  InitMethod method = InitMethod::kBuiltin;
  // builtin
  ViewGraphMode view_graph = ViewGraphMode::kSequential;  // sequences: name order
  std::vector<int> sequence_offsets{1, 2, 3};             // pairs (k, k+d)
  bool sequence_wrap = true;          // also pairs across the end of the sequence (orbits)
  int sequence_extra_neighbours = 2;  // sequences: also each image's most similar images ...
  double min_similarity = 0.5;        // ... when their thumbnail NCC reaches this
  int unordered_neighbours = 5;                           // most similar images per image
  int max_side = 640;               // working resolution (px, longest side)
  int fallback_resolutions = 2;     // retries at 3/4 the working side while views stay unregistered
  int query_frames = 0;             // 0: every image seeds tracks where none reach yet
  int grid_spacing = 10;            // px at working resolution
  double fb_threshold_px = 1.0;     // at working resolution
  int dis_preset = 2;               // 0 ultrafast, 1 fast, 2 medium
  double presmooth_px = 1.0;        // Gaussian sigma (px at working resolution) on the grey images
                                    // that flow and SIFT see (docs/results.md, issue 6, session 9)
  double heavy_presmooth_px = 3.0;  // a heavy pass runs when the first model's mean reprojection
  double heavy_blur_error_px = 0.5; // error (working px) exceeds this; heavy_presmooth_px 0: never.
  // That pass is estimated blur paths and blur-equalised flow at the first sigma (kBlurPaths), or
  // the images low-passed by heavy_presmooth_px (kPresmooth); either is kept if it registers as
  // many views. Where views stay unregistered the low-pass runs in any case (it registers more).
  HeavyPass heavy_pass = HeavyPass::kBlurPaths;
  bool fine_flow_refit = true;      // refit the model with full-resolution flow tracks ...
  double fine_refit_max_error_ratio = 0.9;  // ... kept below this x the mean reprojection error
  bool feature_tracks = true;       // add SIFT tracks (matched on the flow's trusted pairs) ...
  double feature_weight = 3.0;      // ... weighted this much above a flow observation
  double focal_px = 0;              // full resolution; 0: EXIF, else 1.2 * max(W, H)
  bool refine_focal = true;
  math::CameraModel camera_model = math::CameraModel::kPinhole;  // or kSimpleRadial
  double min_tri_angle_deg = 1.5;
  // Each image's blur path (full-resolution px, name order), or empty: flow then runs between
  // blur-equalised pairs (core/sfm/cross_blur.hpp). `bench init --gt-blur-paths` fills it from GT.
  std::vector<BlurPath> blur_paths;
  // Or estimate them from the blurry images from the first pass on (core/sfm/blur_path_estimation.hpp).
  // By default only the heavy pass does: at light blur it costs accuracy (docs/results.md, issue 6,
  // session 12).
  bool estimate_blur_paths = false;
  // colmap
  std::filesystem::path colmap_binary = "/usr/bin/colmap";
  bool colmap_sequential = false;   // sequential_matcher instead of exhaustive_matcher
  bool keep_workspace = false;
  // import
  std::filesystem::path import_model;  // empty: SCENE/sparse/0 or SCENE/sparse
  // all
  int threads = 2;
  bool quiet = false;               // no progress lines on stderr
};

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
  std::vector<std::pair<std::string, double>> timings;  // stage -> seconds
  double seconds = 0;
};

struct InitResult {
  io::ColmapModel model;  // registered images only; image ids = 1 + index in name order
  InitStats stats;
};

// Runs options.method on SCENE (a scene folder with images/, or a plain folder of images).
InitResult initialize(const std::filesystem::path& scene, const InitOptions& options);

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

// "builtin" | "colmap" | "import"; throws prism3d::Error otherwise.
InitMethod parse_init_method(const std::string& name);
// "paths" or "presmooth"; throws prism3d::Error otherwise.
HeavyPass parse_heavy_pass(const std::string& name);

}  // namespace prism3d::sfm
