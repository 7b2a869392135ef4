#pragma once
// Plain data passed from the CPU rasterizer to its per-tile SIMD kernels. It holds no library
// types on purpose: the AVX-512 kernels are compiled under a target pragma and must not
// instantiate inline library code that the rest of the program could pick up.
#include <cstdint>

namespace prism3d::render::cpu {

// One projected Gaussian as the kernels read it (64 bytes, one cache line).
struct alignas(64) Splat {
  float mx, my;        // 2-D mean (pixels)
  float a, b, c;       // conic
  float opacity;
  float r, g, bl;      // clamped colour
  float z;             // camera depth
  float ext_y;         // half height (pixels) of the region where alpha >= 1/255 can hold
  float tau;           // sigma <= tau  <=>  opacity e^-sigma >= 1/255
  float positive;      // bit ch set where the raw colour channel ch was > 0 (not clamped)
  float pad[3];
};

struct TileImages {
  int width;          // image width = row stride
  float* color;       // [H][W][3]
  float* alpha;       // [H][W]
  float* depth;       // [H][W]
  float* t_final;     // [H][W]
  int32_t* n_contrib; // [H][W] 1 + list position of the last contributor (0: none)
};

struct TileJob {
  const Splat* splats;    // indexed by Gaussian id
  const uint32_t* list;   // Gaussian ids of this tile, front to back
  int count;
  int x0, y0;             // pixel origin of the tile
  int w, h;               // valid pixels (<= 16) at the image border
  float bg[3];
};

struct TileGradIn {
  const float* d_color;   // may be null
  const float* d_alpha;   // may be null
  const float* d_depth;   // may be null
  const float* depth;     // forward depth output
};

// Per list entry: d(mean2d x, y), d(conic a, b, c), d(opacity), d(colour rgb), d(depth).
inline constexpr int kSlotFloats = 10;

struct TileGradOut {
  float* slots;           // [rows][kSlotFloats] of the whole frame
  const uint32_t* row;    // [count]: the slot row of each list entry (grouped by Gaussian)
  double d_bg[3];         // sum over the tile's pixels of T_final * dL/dC
};

void forward_tile_avx2(const TileJob& job, const TileImages& img);
void backward_tile_avx2(const TileJob& job, const TileImages& img, const TileGradIn& gin,
                        TileGradOut& out);
void forward_tile_avx512(const TileJob& job, const TileImages& img);
void backward_tile_avx512(const TileJob& job, const TileImages& img, const TileGradIn& gin,
                          TileGradOut& out);

}  // namespace prism3d::render::cpu
