#pragma once
// A fly-through: the Gaussians rendered from a list of cameras, written as a video (or, for a
// folder or when no codec opens, a PNG sequence). `prism3d render --path`, the demo and the
// studio's camera path all write theirs through here.
#include <atomic>
#include <filesystem>
#include <functional>
#include <vector>

#include "core/io/video.hpp"
#include "core/render/camera.hpp"
#include "core/render/gaussians.hpp"
#include "core/render/rasterizer_factory.hpp"

namespace prism3d::io {

struct FlythroughRenderOptions {
  int sh_degree = 3;  // clamped to the Gaussians' own degree by the caller
  double fps = 24;
  render::Backend backend = render::Backend::kCpu;
  int threads = 0;  // 0: all cores
};

// Renders g from every camera (all the same size; even for a video) into out: a .mp4/.avi/.mkv/
// .mov file through write_video, anything else a folder of frame_00000.png... on_frame(k) is
// called after frame k (progress). A set cancel flag stops at the next frame and throws
// prism3d::Error ("cancelled"), leaving no partial video. Throws prism3d::Error naming out on
// bad input.
VideoResult write_flythrough(const render::Gaussians& g, const std::vector<render::Camera>& cameras,
                             const std::filesystem::path& out, const FlythroughRenderOptions& options,
                             const std::function<void(int)>& on_frame = {}, const std::atomic<bool>* cancel = nullptr);

}  // namespace prism3d::io
