#pragma once
// Builds textured triangle meshes (world coordinates + texture coordinates in texture repeats)
// for the procedural presets: quads, boxes, cylinders, ellipsoids.
#include <Eigen/Core>
#include <array>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

namespace prism3d::synth {

class MeshBuilder {
 public:
  // A parallelogram origin + a·e1 + b·e2 (a, b in [0,1]); `tile` = world size of one texture repeat.
  MeshBuilder& quad(const Eigen::Vector3d& origin, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double tile);
  // Axis-aligned box given its minimum corner and size.
  MeshBuilder& box(const Eigen::Vector3d& min_corner, const Eigen::Vector3d& size, double tile);
  // Vertical cylinder (z axis), with caps unless it is a surrounding wall (caps = false).
  MeshBuilder& cylinder(const Eigen::Vector3d& base, double radius, double height, double tile, int segments = 48,
                        bool caps = true);
  // Ellipsoid with semi-axes r; the texture wraps `repeats` times around.
  MeshBuilder& ellipsoid(const Eigen::Vector3d& centre, const Eigen::Vector3d& r, double repeats, int segments = 48);
  // Multiplies every texture coordinate by s (s < 1: fewer, larger texture repeats).
  MeshBuilder& scale_uv(double s);
  vtkSmartPointer<vtkPolyData> build() const;

 private:
  int add(const Eigen::Vector3d& p, double u, double v);
  std::vector<Eigen::Vector3d> points_;
  std::vector<Eigen::Vector2d> uv_;
  std::vector<std::array<int, 3>> tris_;
};

}  // namespace prism3d::synth
