#pragma once
// A scene to render: textured world-space meshes (built-in presets) or a user mesh file imported
// through VTK, with the camera path that the benchmark views follow.
#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include "core/synth/texture.hpp"

namespace prism3d::synth {

struct SceneObject {
  vtkSmartPointer<vtkPolyData> mesh;  // world coordinates, with texture coordinates
  int texture = -1;                   // index into Scene::textures
};

struct Scene {
  std::string name;
  std::vector<TextureImage> textures;
  std::vector<SceneObject> objects;
  std::filesystem::path mesh_file;  // when set, imported instead of `objects` (OBJ/PLY/glTF)
  bool unlit = true;                // flat texture colour: brightness constant across views
  Eigen::Vector3d background{0.5, 0.5, 0.5};
  double near_clip = 0.05, far_clip = 100;
  double hfov_deg = 60;
  double shake_scale = 1.0;      // scene units per "metre" of --shake-trans (object scenes are small)
  double shake_rot_scale = 1.0;  // multiplies --shake-rot (distant content hides small rotations)
  // Camera-to-world pose along the path, s in [0, 1]: training view k uses s = k / N, test
  // views the midpoints between training views.
  std::function<Eigen::Isometry3d(double)> path;
};

// The built-in presets: "room" (indoor, cameras inside looking through the centre), "object"
// (object-centric orbit), "forward" (forward-facing outdoor-like, LLFF style).
std::vector<std::string> preset_names();
Scene make_preset(const std::string& name, std::uint64_t seed, int texture_size = 512);
// A scene from a user mesh; the orbit path is set once its bounds are known (see renderer).
Scene make_mesh_scene(const std::filesystem::path& file);
// An orbit around an axis-aligned box (xmin, xmax, ymin, ymax, zmin, zmax), z up.
std::function<Eigen::Isometry3d(double)> orbit_path(const std::array<double, 6>& bounds);

}  // namespace prism3d::synth
