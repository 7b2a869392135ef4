// The built-in benchmark scenes. Every surface carries a procedural texture with detail at
// several scales (SfM and events need it) and is rendered unlit.
#include <cmath>

#include "core/common/error.hpp"
#include "core/synth/mesh_builder.hpp"
#include "core/synth/pose.hpp"
#include "core/synth/rng.hpp"
#include "core/synth/scene.hpp"

namespace prism3d::synth {
namespace {

using V3 = Eigen::Vector3d;
using TK = TextureKind;

int g_texture_size = 512;  // set by make_preset for the scene being built

int add_texture(Scene& s, TK kind, std::uint64_t seed, const Rgb& a, const Rgb& b) {
  s.textures.push_back(make_texture(kind, g_texture_size, seed, a, b));
  return static_cast<int>(s.textures.size()) - 1;
}
// Every texture repeat is stretched this much more than the `tile` sizes below say: a texture
// that repeats every metre or so (with the checkered floor's 8x8 tiles per repeat) made the
// views a periodic lattice, and wrong-but-consistent matches between repeats broke COLMAP even
// on the sharp room and our own SfM (docs/benchmarks.md#measurements-behind-the-codes-choices).
constexpr double kRepeatStretch = 3.0;
void add(Scene& s, MeshBuilder m, int tex) { s.objects.push_back({m.scale_uv(1.0 / kRepeatStretch).build(), tex}); }

Scene make_room(std::uint64_t seed) {
  Scene s;
  s.name = "room";
  s.hfov_deg = 70;
  s.near_clip = 0.03;
  s.far_clip = 30;
  Rng rng(seed);
  const double X = 3.5, Y = 3.0, Z = 2.8;
  const int bricks = add_texture(s, TK::kBricks, seed + 1, {0.62, 0.30, 0.22}, {0.78, 0.55, 0.40});
  const int plaster = add_texture(s, TK::kPlaster, seed + 2, {0.82, 0.78, 0.70}, {0.52, 0.48, 0.42});
  const int stone = add_texture(s, TK::kStone, seed + 3, {0.45, 0.47, 0.50}, {0.75, 0.72, 0.66});
  const int paper = add_texture(s, TK::kPatches, seed + 4, {0.70, 0.62, 0.45}, {0.35, 0.45, 0.60});
  const int tiles = add_texture(s, TK::kTiles, seed + 5, {0.70, 0.66, 0.58}, {0.40, 0.32, 0.26});
  const int wood = add_texture(s, TK::kWood, seed + 6, {0.55, 0.36, 0.20}, {0.30, 0.18, 0.09});
  const int fabric = add_texture(s, TK::kFabric, seed + 7, {0.25, 0.35, 0.55}, {0.60, 0.25, 0.22});
  const int marble = add_texture(s, TK::kMarble, seed + 8, {0.90, 0.88, 0.84}, {0.35, 0.33, 0.36});
  const int poster = add_texture(s, TK::kPatches, seed + 9, {0.85, 0.35, 0.20}, {0.15, 0.45, 0.70});
  const int foliage = add_texture(s, TK::kFoliage, seed + 10, {0.20, 0.45, 0.15}, {0.55, 0.65, 0.25});
  // Walls, floor, ceiling (facing inwards; unlit rendering does not care about orientation).
  add(s, MeshBuilder().quad({-X, -Y, 0}, {0, 2 * Y, 0}, {0, 0, Z}, 1.4), bricks);
  add(s, MeshBuilder().quad({X, -Y, 0}, {0, 2 * Y, 0}, {0, 0, Z}, 2.0), paper);
  add(s, MeshBuilder().quad({-X, -Y, 0}, {2 * X, 0, 0}, {0, 0, Z}, 1.8), stone);
  add(s, MeshBuilder().quad({-X, Y, 0}, {2 * X, 0, 0}, {0, 0, Z}, 2.5), plaster);
  add(s, MeshBuilder().quad({-X, -Y, 0}, {2 * X, 0, 0}, {0, 2 * Y, 0}, 2.0), tiles);
  add(s, MeshBuilder().quad({-X, -Y, Z}, {2 * X, 0, 0}, {0, 2 * Y, 0}, 3.0), plaster);
  // Posters and a rug add strong, distinct texture.
  add(s, MeshBuilder().quad({-1.2, Y - 0.01, 0.9}, {1.4, 0, 0}, {0, 0, 1.1}, 1.4), poster);
  add(s, MeshBuilder().quad({X - 0.01, 0.8, 1.0}, {0, 1.2, 0}, {0, 0, 0.9}, 1.2), poster);
  add(s, MeshBuilder().quad({-1.0, -0.8, 0.005}, {2.0, 0, 0}, {0, 1.6, 0}, 2.0), fabric);
  // Furniture around the walls, away from the camera ring (radius ~0.9 around the centre).
  // Table with legs.
  MeshBuilder table;
  table.box({1.6, -2.2, 0.72}, {1.4, 0.8, 0.06}, 1.0);
  for (double dx : {0.05, 1.27})
    for (double dy : {0.05, 0.67}) table.box({1.6 + dx, -2.2 + dy, 0}, {0.08, 0.08, 0.72}, 0.5);
  add(s, table, wood);
  // Shelf against the brick wall, and boxes on and around it.
  add(s, MeshBuilder().box({-X + 0.05, -1.5, 0}, {0.45, 1.6, 1.8}, 1.0), wood);
  for (int i = 0; i < 6; ++i) {
    const double sz = rng.uniform(0.18, 0.35);
    const int tex = i % 3 == 0 ? poster : (i % 3 == 1 ? paper : stone);
    add(s, MeshBuilder().box({rng.uniform(-2.9, -2.2), rng.uniform(-2.6, 2.2), 0}, {sz, sz * 1.2, sz}, 0.4), tex);
  }
  // Sofa-like blocks.
  add(s, MeshBuilder().box({-1.5, 2.1, 0}, {2.2, 0.8, 0.45}, 0.8).box({-1.5, 2.6, 0.45}, {2.2, 0.3, 0.45}, 0.8),
      fabric);
  // Vase, ball and a plant.
  add(s, MeshBuilder().cylinder({2.6, 1.9, 0}, 0.22, 0.7, 0.5), marble);
  add(s, MeshBuilder().ellipsoid({2.0, -1.8, 1.0}, {0.18, 0.18, 0.18}, 2), poster);
  add(s, MeshBuilder().cylinder({2.7, -0.6, 0}, 0.18, 0.45, 0.4), stone);
  add(s, MeshBuilder().ellipsoid({2.7, -0.6, 0.85}, {0.35, 0.35, 0.45}, 3), foliage);
  // A low coffee table in the middle with a few objects on it.
  add(s, MeshBuilder().box({-0.35, -0.3, 0.0}, {0.7, 0.6, 0.38}, 0.7), marble);
  add(s, MeshBuilder().box({-0.2, -0.15, 0.38}, {0.16, 0.22, 0.12}, 0.3), poster);
  add(s, MeshBuilder().ellipsoid({0.15, 0.1, 0.46}, {0.08, 0.08, 0.08}, 2), wood);
  s.background = {0.5, 0.5, 0.5};
  // Cameras on a ring around the centre, each looking through the centre at the far wall.
  s.path = [](double u) {
    const double th = 2 * M_PI * u;
    const V3 d(std::cos(th), std::sin(th), 0);
    const double r = 0.9 * (1 + 0.15 * std::sin(3 * th));
    const V3 eye = V3(0, 0, 1.45 + 0.1 * std::sin(2 * th)) - r * d;
    const V3 target = V3(0, 0, 0.95) + 2.0 * d;
    return look_at(eye, target, V3(0, 0, 1));
  };
  return s;
}

Scene make_object(std::uint64_t seed) {
  Scene s;
  s.name = "object";
  s.hfov_deg = 50;
  s.near_clip = 0.05;
  s.far_clip = 40;
  s.shake_scale = 0.6;
  const int marble = add_texture(s, TK::kMarble, seed + 1, {0.88, 0.86, 0.80}, {0.30, 0.30, 0.34});
  const int poster = add_texture(s, TK::kPatches, seed + 2, {0.80, 0.30, 0.20}, {0.15, 0.40, 0.75});
  const int wood = add_texture(s, TK::kWood, seed + 3, {0.60, 0.40, 0.22}, {0.32, 0.19, 0.10});
  const int stone = add_texture(s, TK::kStone, seed + 4, {0.40, 0.42, 0.46}, {0.72, 0.68, 0.60});
  const int tiles = add_texture(s, TK::kTiles, seed + 5, {0.72, 0.70, 0.62}, {0.35, 0.30, 0.28});
  const int hedge = add_texture(s, TK::kFoliage, seed + 6, {0.18, 0.40, 0.14}, {0.50, 0.62, 0.22});
  const int bricks = add_texture(s, TK::kBricks, seed + 7, {0.60, 0.32, 0.24}, {0.76, 0.58, 0.42});
  const int fabric = add_texture(s, TK::kFabric, seed + 8, {0.62, 0.55, 0.30}, {0.25, 0.30, 0.50});
  // Ground, a pedestal and a composite "sculpture" on it.
  add(s, MeshBuilder().quad({-8, -8, 0}, {16, 0, 0}, {0, 16, 0}, 1.2), tiles);
  add(s, MeshBuilder().box({-0.45, -0.45, 0}, {0.9, 0.9, 0.5}, 0.6), stone);
  add(s, MeshBuilder().cylinder({0, 0, 0.5}, 0.25, 0.55, 0.5), marble);
  add(s, MeshBuilder().ellipsoid({0, 0, 1.25}, {0.3, 0.3, 0.26}, 2), poster);
  add(s, MeshBuilder().box({0.12, -0.35, 0.5}, {0.25, 0.2, 0.3}, 0.3), wood);
  add(s, MeshBuilder().ellipsoid({-0.3, 0.25, 0.62}, {0.12, 0.12, 0.12}, 2), fabric);
  add(s, MeshBuilder().box({-0.1, -0.1, 1.5}, {0.2, 0.2, 0.2}, 0.25), bricks);
  // Scattered props on the ground so that every view has texture at several depths.
  Rng rng(seed);
  for (int i = 0; i < 8; ++i) {
    const double a = 2 * M_PI * (i + rng.uniform(0, 0.5)) / 8, r = rng.uniform(1.1, 1.6);
    const double sz = rng.uniform(0.12, 0.25);
    const int tex = i % 2 ? wood : poster;
    add(s, MeshBuilder().box({r * std::cos(a), r * std::sin(a), 0}, {sz, sz, sz * 1.5}, 0.3), tex);
  }
  // A surrounding wall: a textured background instead of a flat colour.
  MeshBuilder wall;
  wall.cylinder({0, 0, 0}, 7.0, 3.5, 1.5, 96, false);
  add(s, wall, bricks);
  add(s, MeshBuilder().cylinder({0, 0, 0}, 6.6, 1.2, 1.0, 96, false), hedge);
  s.background = {0.62, 0.72, 0.86};
  s.path = [](double u) {
    const double az = 2 * M_PI * u;
    const double el = (24 + 10 * std::sin(4 * M_PI * u)) * M_PI / 180;
    const double r = 3.0 + 0.3 * std::cos(6 * M_PI * u);
    const V3 eye(r * std::cos(el) * std::cos(az), r * std::cos(el) * std::sin(az), 0.7 + r * std::sin(el));
    return look_at(eye, V3(0, 0, 0.8), V3(0, 0, 1));
  };
  return s;
}

Scene make_forward(std::uint64_t seed) {
  Scene s;
  s.name = "forward";
  s.hfov_deg = 60;
  // Its content is 3-20 m away, so the default shake hardly blurs it; 1.8x rotation and 2x
  // translation give the paper's pattern, COLMAP failing from level 7
  // (docs/benchmarks.md#measurements-behind-the-codes-choices).
  s.shake_scale = 2.0;
  s.shake_rot_scale = 1.8;
  s.near_clip = 0.1;
  s.far_clip = 120;
  Rng rng(seed);
  const int ground = add_texture(s, TK::kGround, seed + 1, {0.42, 0.36, 0.24}, {0.30, 0.40, 0.20});
  const int bark = add_texture(s, TK::kBark, seed + 2, {0.35, 0.25, 0.16}, {0.20, 0.14, 0.09});
  const int leaves = add_texture(s, TK::kFoliage, seed + 3, {0.15, 0.38, 0.12}, {0.55, 0.65, 0.20});
  const int rock = add_texture(s, TK::kStone, seed + 4, {0.42, 0.42, 0.44}, {0.65, 0.60, 0.52});
  const int bricks = add_texture(s, TK::kBricks, seed + 5, {0.58, 0.34, 0.26}, {0.74, 0.60, 0.46});
  const int sky = add_texture(s, TK::kSky, seed + 6, {0.55, 0.68, 0.88}, {0.30, 0.48, 0.80});
  const int wood = add_texture(s, TK::kWood, seed + 7, {0.58, 0.42, 0.26}, {0.34, 0.22, 0.12});
  const int sign = add_texture(s, TK::kPatches, seed + 8, {0.85, 0.65, 0.20}, {0.20, 0.35, 0.65});
  add(s, MeshBuilder().quad({-25, -3, 0}, {50, 0, 0}, {0, 45, 0}, 2.0), ground);
  add(s, MeshBuilder().quad({-30, 40, 0}, {60, 0, 0}, {0, 0, 30}, 30.0), sky);
  add(s, MeshBuilder().quad({-12, 20, 0}, {24, 0, 0}, {0, 0, 4}, 2.0), bricks);
  // Trees at several depths, rocks and a fence: strong parallax for a forward-facing rig.
  for (int i = 0; i < 9; ++i) {
    const double x = -7 + 14.0 * (i + rng.uniform(0.1, 0.9)) / 9, y = rng.uniform(5, 17);
    const double h = rng.uniform(1.6, 3.0), r = rng.uniform(0.12, 0.25);
    add(s, MeshBuilder().cylinder({x, y, 0}, r, h, 0.8, 24), bark);
    const double cr = rng.uniform(0.8, 1.5);
    add(s, MeshBuilder().ellipsoid({x, y, h + 0.6 * cr}, {cr, cr, 1.2 * cr}, 4, 32), leaves);
  }
  for (int i = 0; i < 7; ++i) {
    const double x = rng.uniform(-4, 4), y = rng.uniform(3, 10), r = rng.uniform(0.25, 0.6);
    add(s, MeshBuilder().ellipsoid({x, y, 0.3 * r}, {r * 1.3, r, r * 0.8}, 2, 32), rock);
  }
  MeshBuilder fence;
  for (int i = 0; i < 12; ++i) fence.box({-5.5 + i, 4.0, 0}, {0.12, 0.12, 1.0}, 0.5);
  fence.box({-5.5, 4.0, 0.75}, {11.1, 0.06, 0.12}, 0.8).box({-5.5, 4.0, 0.35}, {11.1, 0.06, 0.12}, 0.8);
  add(s, fence, wood);
  add(s, MeshBuilder().quad({1.2, 6.5, 0.8}, {1.2, 0, 0}, {0, 0, 0.9}, 1.2), sign);
  add(s, MeshBuilder().box({1.7, 6.55, 0}, {0.1, 0.1, 0.8}, 0.5), wood);
  s.background = {0.55, 0.68, 0.88};
  // LLFF-like: positions on a spiral in a small plane, all looking forward.
  s.path = [](double u) {
    const double a = 4 * M_PI * u;
    const double r = 0.45 * (0.55 + 0.45 * std::cos(2 * M_PI * u));
    const V3 eye(r * std::cos(a), -0.1 * std::sin(2 * M_PI * u), 1.5 + 0.5 * r * std::sin(a));
    const V3 target(0.3 * std::cos(a + 0.5), 10.0, 1.3 + 0.15 * std::sin(a));
    return look_at(eye, target, V3(0, 0, 1));
  };
  return s;
}

}  // namespace

std::vector<std::string> preset_names() { return {"room", "object", "forward"}; }

Scene make_preset(const std::string& name, std::uint64_t seed, int texture_size) {
  if (texture_size < 16 || texture_size > 4096) throw Error("synth: texture size must be in 16..4096");
  g_texture_size = texture_size;
  if (name == "room") return make_room(seed);
  if (name == "object") return make_object(seed);
  if (name == "forward") return make_forward(seed);
  throw Error("synth: unknown preset '" + name + "' (expected room, object, forward or all)");
}

Scene make_mesh_scene(const std::filesystem::path& file) {
  Scene s;
  s.name = file.stem().string();
  s.mesh_file = file;
  s.unlit = false;
  s.hfov_deg = 50;
  return s;
}

std::function<Eigen::Isometry3d(double)> orbit_path(const std::array<double, 6>& b) {
  const V3 lo(b[0], b[2], b[4]), hi(b[1], b[3], b[5]);
  const V3 c = 0.5 * (lo + hi);
  const double radius = std::max(1e-3, 0.5 * (hi - lo).norm());
  return [c, radius](double u) {
    const double az = 2 * M_PI * u;
    const double el = (20 + 12 * std::sin(4 * M_PI * u)) * M_PI / 180;
    const double r = 2.6 * radius;
    const V3 eye = c + r * V3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    return look_at(eye, c, V3(0, 0, 1));
  };
}

}  // namespace prism3d::synth
