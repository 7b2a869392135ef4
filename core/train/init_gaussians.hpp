#pragma once
// Initial Gaussians (docs/method.md#initial-gaussians) from an SfM point cloud or uniformly at random, and the scene
// scale (docs/method.md#scene-scale) that scales the means learning rate and the 3-D size thresholds.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/render/camera.hpp"
#include "core/render/gaussians.hpp"
#include "core/train/rng.hpp"

namespace prism3d::train {

inline constexpr double kShC0 = 0.28209479177387814;

struct InitOptions {
  float init_opacity = 0.5f;  // gsplat MCMC preset / 3dgs-mcmc
  float init_scale = 0.1f;    // s = init_scale * sqrt(mean squared distance to 3 NN)
};

// Root of the mean squared distance from each point to its 3 nearest other points (fewer when
// the cloud has fewer than 4 points), clamped to >= sqrt(1e-7) like 3DGS' dist2 clamp (so
// duplicate points get a tiny but finite size). KD-tree (nanoflann); a single point gives the
// clamp value.
std::vector<float> knn3_rms_distance(std::span<const Eigen::Vector3d> points);

// Gaussians at the points: sh0 = (rgb/255 - 0.5)/C0, sh_rest 0, opacity init_opacity (logit),
// isotropic log scale log(init_scale * knn3_rms_distance), identity quaternions (1,0,0,0).
// rgb must have the same length as points.
render::Gaussians gaussians_from_points(std::span<const Eigen::Vector3d> points,
                                        std::span<const std::array<std::uint8_t, 3>> rgb,
                                        const InitOptions& options = {});

// Adds points until the cloud holds min_count: each new point is a random existing point moved by
// a normal offset of its own 3-NN spacing, with its colour. MCMC grows the Gaussians by 5 % per
// refinement only, so from a sparse SfM cloud (COLMAP's on blurry images) a run ends with too few
// Gaussians to fit the images (docs/benchmarks.md#measurements-behind-the-codes-choices);
// filling around the points keeps their geometry. Nothing happens to an empty cloud or one that
// is large enough.
void top_up_points(std::vector<Eigen::Vector3d>& points, std::vector<std::array<std::uint8_t, 3>>& rgb,
                   std::size_t min_count, Rng& rng);

// gsplat random init: `count` points uniform in centre + [-extent, extent]^3 with uniform random
// colours, then as gaussians_from_points.
render::Gaussians random_gaussians(std::size_t count, const Eigen::Vector3d& centre, double extent, Rng& rng,
                                   const InitOptions& options = {});

// 1.1 * max_i |c_i - mean(c)| (3DGS getNerfppNorm radius). Zero cameras give 1 (a neutral
// scale); a single camera gives 0 * 1.1 = 0, so callers should treat tiny values specially.
double scene_scale(std::span<const Eigen::Vector3d> camera_centres);
double scene_scale(std::span<const render::Camera> cameras);  // of their centres

}  // namespace prism3d::train
