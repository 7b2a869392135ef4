#pragma once
// Offscreen VTK renderer of a Scene with an exact pinhole K and OpenCV-axes poses. Debian's VTK
// renders through X only: the constructor throws prism3d::Error when DISPLAY is unset or the
// X server cannot be reached (core/synth/x_display.hpp retries a refused first connection).
#include <array>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "core/io/image.hpp"
#include "core/synth/pose.hpp"
#include "core/synth/scene.hpp"

namespace prism3d::synth {

struct RenderedFrame {
  io::Image linear;          // linear RGB at the output size (supersampled, box filtered)
  std::vector<float> depth;  // camera-frame z per output pixel (minimum over its samples); inf = none
};

class SceneRenderer {
 public:
  // supersample: each output pixel averages s×s rendered samples in linear light.
  SceneRenderer(const Scene& scene, int width, int height, int supersample = 2);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  RenderedFrame render(const Intrinsics& K, const Eigen::Isometry3d& c2w, bool with_depth = false);
  // Near/far planes of the projection (defaults from the Scene).
  void set_clip_range(double near_clip, double far_clip);
  // World-space bounds of everything rendered (xmin, xmax, ymin, ymax, zmin, zmax).
  std::array<double, 6> bounds() const;
  // How often the X connection had to be retried before it opened (0 normally).
  int x_connection_retries() const;

  // Throws prism3d::Error with a hint to use xvfb-run when no X display is available.
  static void require_display();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace prism3d::synth
