#pragma once
// The options of sfm::initialize, nested by pipeline stage and checked as COLMAP's
// IncrementalPipelineOptions are: one doc line per field, Check() names the field that is wrong.
#include <filesystem>
#include <string>
#include <vector>

#include "core/events/edi.hpp"
#include "core/math/camera_models.hpp"
#include "core/sfm/cross_blur.hpp"

namespace prism3d::sfm {

enum class InitMethod { kBuiltin, kColmap, kImport };
// What the builtin SfM redoes under heavy blur (see InitOptions::HeavyBlurOptions).
enum class HeavyPass { kBlurPaths, kPresmooth };
enum class ViewGraphMode { kSequential, kUnordered };

// "builtin" | "colmap" | "import"; throws prism3d::Error otherwise.
InitMethod parse_init_method(const std::string& name);
const char* to_string(InitMethod method);
// "paths" | "presmooth"; throws prism3d::Error otherwise.
HeavyPass parse_heavy_pass(const std::string& name);
const char* to_string(HeavyPass pass);
// "sequential" | "unordered"; throws prism3d::Error otherwise.
ViewGraphMode parse_view_graph_mode(const std::string& name);
const char* to_string(ViewGraphMode mode);
// The camera models the builtin SfM estimates: "pinhole" | "simple_radial"; throws prism3d::Error otherwise.
math::CameraModel parse_init_camera_model(const std::string& name);
const char* init_camera_model_name(math::CameraModel model);

struct InitOptions {
  // Which image pairs the builtin SfM tracks flow between.
  struct ViewGraphOptions {
    ViewGraphMode mode = ViewGraphMode::kSequential;  // sequences: name order; unordered: a photo set
    std::vector<int> sequence_offsets{1, 2, 3};       // sequential: pairs (k, k+d)
    bool sequence_wrap = true;                        // sequential: also pairs across the end of the sequence (orbits)
    int sequence_extra_neighbours = 2;                // sequential: also each image's most similar images ...
    double min_similarity = 0.5;                      // ... when their thumbnail NCC reaches this
    int unordered_neighbours = 5;                     // unordered: most similar images per image
    void Check() const;
  };

  // The working images and the dense flow tracks on them.
  struct FlowOptions {
    int max_side = 640;            // working resolution (px, longest side)
    double presmooth_px = 1.0;     // Gaussian sigma (working px) on the grey images flow and SIFT see; 0: none
    int query_frames = 0;          // 0: every image seeds tracks where none reach yet
    int grid_spacing = 10;         // query grid spacing (working px)
    double fb_threshold_px = 1.0;  // forward-backward consistency threshold (working px)
    int dis_preset = 2;            // DIS optical flow: 0 ultrafast, 1 fast, 2 medium
    // Each image's blur path (full-resolution px, name order), or empty: flow then runs between
    // blur-equalised pairs (core/sfm/cross_blur.hpp). `bench init --gt-blur-paths` fills it from GT.
    std::vector<BlurPath> blur_paths;
    // Estimate them from the blurry images from the first pass on (by default only the heavy pass
    // does: at light blur they cost accuracy, docs/benchmarks.md).
    bool estimate_blur_paths = false;
    // Pair only neighbours (and confirmed loop closures) when a sequence's views are far apart
    // (TrackingOptions::drop_wide_steps); the builtin driver sets it for its second reconstruction.
    bool drop_wide_steps = false;
    void Check() const;
  };

  // SIFT tracks matched on the pairs the flow trusts, added to the flow tracks.
  struct FeatureTrackOptions {
    bool enabled = true;  // add them
    double weight = 3.0;  // weight of a SIFT observation (x a flow observation's)
    void Check() const;
  };

  // The second pass run when the first model's mean reprojection error says the blur is heavy.
  struct HeavyBlurOptions {
    HeavyPass pass = HeavyPass::kBlurPaths;  // estimated blur paths, or the images low-passed by presmooth_px
    double error_px = 0.5;                   // heavy: the first model's mean error (working px) exceeds this
    // kPresmooth's sigma (working px); also the low-pass run where views stay unregistered; 0: no heavy pass.
    double presmooth_px = 3.0;
    void Check() const;
  };

  // Refits of the finished model.
  struct RefitOptions {
    bool fine_flow = true;              // refit with full-resolution flow tracks ...
    double fine_max_error_ratio = 0.9;  // ... kept below this x the mean reprojection error
    void Check() const;
  };

  // Retries at smaller working resolutions while views stay unregistered.
  struct RetryOptions {
    int resolutions = 2;        // retries (0: none), each kept only if it registers more views
    double side_factor = 0.75;  // each retry's working side: this x the previous one
    int min_side = 64;          // no retry below this working side (px)
    void Check() const;
  };

  // The camera and the incremental reconstruction.
  struct ReconstructionOptions {
    double focal_px = 0;       // full resolution; 0: EXIF, else estimated from the best pairs
    bool refine_focal = true;  // refine the focal length in bundle adjustment
    math::CameraModel camera_model = math::CameraModel::kPinhole;  // or kSimpleRadial
    // Builtin: kSimpleRadial instead when the photos' EXIF names a camera (Make or Model): real
    // lenses distort (docs/benchmarks.md, real photos); rendered scenes carry no EXIF.
    bool camera_from_exif = true;
    double min_tri_angle_deg = 1.5;  // triangulation angle a new point needs
    void Check() const;
  };

  // --method colmap.
  struct ColmapOptions {
    std::filesystem::path binary = "/usr/bin/colmap";  // the COLMAP 3.8 executable
    bool sequential_matcher = false;                   // sequential_matcher instead of exhaustive_matcher
    bool keep_workspace = false;                       // keep COLMAP's temporary workspace
    void Check() const;
  };

  // --method import.
  struct ImportOptions {
    std::filesystem::path model;  // a COLMAP model folder; empty: SCENE/sparse/0 or SCENE/sparse
  };

  // PRISM3D-E (initialize_from_events): the initialiser sees EDI pseudo-sharp images.
  struct EventOptions {
    events::EdiOptions edi;         // how the EDI images are made
    std::filesystem::path edi_dir;  // where the EDI scene copy goes; empty: a fresh temporary folder
    void Check() const;
  };

  InitMethod method = InitMethod::kBuiltin;  // builtin dense-flow SfM, COLMAP, or an imported model
  ViewGraphOptions view_graph;
  FlowOptions flow;
  FeatureTrackOptions features;
  HeavyBlurOptions heavy_blur;
  RefitOptions refit;
  RetryOptions retries;
  ReconstructionOptions reconstruction;
  ColmapOptions colmap;
  ImportOptions import;
  EventOptions events;
  int threads = 2;     // flows, focal sweep and starts, COLMAP; 0: all cores (same builtin model for any count)
  bool quiet = false;  // no progress lines on stderr

  // Throws prism3d::Error naming the first field out of range (e.g. "init option flow.grid_spacing").
  void Check() const;
};

// The threads `options.threads` stands for (0: all cores).
int init_threads(const InitOptions& options);

// Every option as `name=value`, one line, for the log.
std::string describe(const InitOptions& options);

}  // namespace prism3d::sfm
