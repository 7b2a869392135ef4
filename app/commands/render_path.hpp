#pragma once
// `prism3d render --path`: a fly-through of a run or PLY along a smooth camera path (through the
// training poses, or an orbit), written as a video or a PNG sequence. The demo calls it too.
#include <filesystem>
#include <string>

#include "core/common/enum_names.hpp"
#include "core/io/video.hpp"
#include "core/math/camera_models.hpp"
#include "core/render/rasterizer_factory.hpp"

namespace prism3d::app {

// interpolate: through the views in name order (math::interpolate_poses); orbit: around the
// scene centre, inside the cameras' hull for a room (math::orbit_poses).
enum class CameraPathKind { kInterpolate, kOrbit };
PRISM3D_ENUM_NAMES(CameraPathKind, {CameraPathKind::kInterpolate, "interpolate"}, {CameraPathKind::kOrbit, "orbit"})

struct FlythroughOptions {
  std::filesystem::path input;       // RUN folder or PLY
  std::filesystem::path camera_dir;  // COLMAP model for poses and intrinsics; empty: the run's own
  CameraPathKind path = CameraPathKind::kInterpolate;
  int frames = 120;
  double fps = 24;
  std::filesystem::path out;  // .mp4/.avi/.mkv/.mov: a video (PNG sequence when no codec opens)
  int width = 0, height = 0;  // 0: the model's resolution (a video's is rounded down to even)
  int sh_degree = 3;
  int threads = 0;
  render::Backend backend = render::Backend::kCpu;
  bool quiet = false;
};

// Renders and writes the fly-through; throws prism3d::Error on bad input.
io::VideoResult render_flythrough(const FlythroughOptions& options);

// RUN/point_cloud.ply of a run folder, or the PLY itself; throws naming the path otherwise.
std::filesystem::path scene_ply(const std::filesystem::path& in);
// Pinhole intrinsics rescaled to width x height (unchanged when width <= 0).
math::CameraIntrinsics scaled_intrinsics(math::CameraIntrinsics pinhole, int width, int height);

}  // namespace prism3d::app
