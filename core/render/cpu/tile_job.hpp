#pragma once
// Plain data passed from the CPU rasterizer to its per-tile SIMD kernels. It holds no library
// types on purpose: the AVX-512 kernels are compiled under a target pragma and must not
// instantiate inline library code that the rest of the program could pick up.
#include <cstddef>
#include <cstdint>

namespace prism3d::render::cpu {

// One projected Gaussian as the kernels read it (64 bytes, one cache line).
struct alignas(64) Splat {
  float mx, my;   // 2-D mean (pixels)
  float a, b, c;  // conic
  float opacity;
  float r, g, bl;  // clamped colour
  float z;         // camera depth
  float ext_y;     // half height (pixels) of the region where alpha >= 1/255 can hold
  float tau;       // sigma <= tau  <=>  opacity e^-sigma >= 1/255
  float positive;  // bit ch set where the raw colour channel ch was > 0 (not clamped)
  float pad[3];
};

struct TileImages {
  int width;           // image width = row stride
  float* color;        // [H][W][3]
  float* alpha;        // [H][W]
  float* depth;        // [H][W]
  float* t_final;      // [H][W]
  int32_t* n_contrib;  // [H][W] 1 + list position of the last contributor (0: none)
};

struct TileJob {
  const Splat* splats;   // indexed by Gaussian id
  const uint32_t* list;  // Gaussian ids of this tile, front to back
  int count;
  int x0, y0;  // pixel origin of the tile
  int w, h;    // valid pixels (<= 16) at the image border
  float bg[3];
};

struct TileGradIn {
  const float* d_color;  // may be null
  const float* d_alpha;  // may be null
  const float* d_depth;  // may be null
  const float* depth;    // forward depth output
};

// Per list entry: d(mean2d x, y), d(conic a, b, c), d(opacity), d(colour rgb), d(depth).
inline constexpr int kSlotFloats = 10;

struct TileGradOut {
  float* slots;         // [rows][kSlotFloats] of the whole frame
  const uint32_t* row;  // [count]: the slot row of each list entry (grouped by Gaussian)
  double d_bg[3];       // sum over the tile's pixels of T_final * dL/dC
};

// Projection of a block of Gaussians (docs/method.md#projection), lane-parallel: the inputs of splat::project
// and splat::sh_color_raw for one camera, as plain data.
struct ProjectIn {
  const float* means;           // [N][3]
  const float* quats;           // [N][4] w x y z (not normalised)
  const float* log_scales;      // [N][3]
  const float* opacity_logits;  // [N]
  const float* sh0;             // [N][3]
  const float* sh_rest;         // [N][15][3]
  float R[9], t[3], center[3];  // world -> camera (row major), camera centre
  float fx, fy, cx, cy, width, height;
  float lim_xp, lim_xn, lim_yp, lim_yn;  // FoV clamp of x/z and y/z (docs/method.md#projection)
  float near_plane, far_plane, eps2d, lambda_floor;
  int sh_degree;
};

inline constexpr int kProjectLanes = 16;

// splat::Projection's fields (and the raw SH colour) for kProjectLanes Gaussians, one per lane.
struct alignas(64) ProjectLanes {
  alignas(64) float px[16], py[16], pz[16];
  float rot[9][16], scale[3][16];
  float cov_cam[6][16];  // xx xy xz yy yz zz
  float tx[16], ty[16];
  float j00[16], j02[16], j11[16], j12[16];
  float cov2d[3][16];  // xx xy yy (eps2d added)
  float conic[3][16], radius[16], mean2d[2][16], opacity[16];
  float color[3][16];  // raw SH colour (before the clamp at 0)
  uint32_t valid;      // bit l: in front (near..far), non-degenerate, radius overlapping the image
  uint32_t clamp_x, clamp_y;
};

// What backward needs of the projection of kProjectLanes consecutive Gaussians (the fields of
// splat::Projection), stored by build_frame straight from ProjectLanes: backward loads it as
// vectors instead of gathering structures. Lanes that were not binned hold garbage.
struct alignas(64) BackwardSaved {
  float p[3][16], rot[9][16], scale[3][16], cov[6][16];  // cov: xx xy xz yy yz zz
  float j00[16], j02[16], j11[16], j12[16], clamp_x[16], clamp_y[16], tx[16], ty[16];
  float conic[3][16], opacity[16], positive[3][16];  // positive: 1 where colour > 0
};

// Lane-parallel projection backward (splat::projection_backward for 16 consecutive Gaussians):
// the caller gathers the parameters and the summed screen gradients of the active lanes, the
// kernel fills the parameter gradients of each lane and the active lanes' pose gradient sum.
struct ProjectBackwardUniform {
  float R[9];       // world -> camera, row-major
  float center[3];  // camera centre (world)
  float fx, fy;
  int sh_degree;
};

// Every array row is 16 floats (64 bytes), so with the struct aligned each row is too (the
// kernels use aligned loads).
struct alignas(64) ProjectBackwardLanes {
  float active[16];  // 1: a binned Gaussian with screen gradients; 0: ignored
  float mean[3][16], quat[4][16], sh_rest[45][16];
  float sg[10][16];  // kSlotFloats layout: mean2d xy, conic abc, opacity, colour rgb, depth
  // Out (g_sh_rest: only the rows of the active SH degree are written).
  float g_mean[3][16], g_quat[4][16], g_log_scale[3][16], g_opacity[16], g_sh0[3][16], g_sh_rest[45][16];
  double pose[6];
};

void project_backward_block_avx2(const ProjectBackwardUniform& u, const BackwardSaved& s, ProjectBackwardLanes& b);
void project_backward_block_avx512(const ProjectBackwardUniform& u, const BackwardSaved& s, ProjectBackwardLanes& b);

// Gaussians i0 .. i0 + count - 1 (count <= kProjectLanes) into lanes 0 .. count - 1.
void project_block_avx2(const ProjectIn& in, std::size_t i0, int count, ProjectLanes& out);
void project_block_avx512(const ProjectIn& in, std::size_t i0, int count, ProjectLanes& out);

void forward_tile_avx2(const TileJob& job, const TileImages& img);
void backward_tile_avx2(const TileJob& job, const TileImages& img, const TileGradIn& gin, TileGradOut& out);
void forward_tile_avx512(const TileJob& job, const TileImages& img);
void backward_tile_avx512(const TileJob& job, const TileImages& img, const TileGradIn& gin, TileGradOut& out);

}  // namespace prism3d::render::cpu
