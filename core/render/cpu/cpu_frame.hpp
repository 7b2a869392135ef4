#pragma once
// One projected, binned view of the fast CPU rasterizer: what forward builds and backward reuses
// (the RenderState of CpuRasterizer).
#include <cstdint>
#include <vector>

#include "core/render/cpu/tile_job.hpp"
#include "core/render/rasterizer.hpp"
#include "core/render/splat_math.hpp"

namespace prism3d::render::cpu {

struct CpuFrame final : RenderState {
  Camera camera;
  RenderOptions options;
  int tiles_x = 0, tiles_y = 0;
  std::vector<Splat> splats;           // [N], meaningful where binned
  std::vector<uint8_t> visible;        // [N] projected into the image (radius > 0)
  std::vector<float> radius;           // [N]
  std::vector<BackwardSaved> saved;    // [ceil(N / 16)]: projection of Gaussians 16b.., for backward
  std::vector<uint32_t> tile_offsets;  // [tiles + 1] into tile_list
  std::vector<uint32_t> tile_list;     // Gaussian ids per tile, front to back
  std::vector<uint32_t> g_offsets;     // [N + 1]: Gaussian i owns rows [g_offsets[i], g_offsets[i+1])
  std::vector<uint32_t> list_to_g;     // [tile_list] that row, in tile order per Gaussian
  std::vector<float> t_final;          // [H][W]
  std::vector<int32_t> n_contrib;      // [H][W]

  // Scratch of build_frame, kept so a recycled frame allocates nothing.
  struct TileSpan {
    int tx0, tx1, ty0, ty1;  // [tx0, tx1) x [ty0, ty1)
  };
  std::vector<TileSpan> span;
  std::vector<uint32_t> depth_key, order, chunk_counts;
  std::vector<uint64_t> sort_a, sort_b;            // (depth key << 32 | id) while sorting
  std::vector<std::vector<uint32_t>> chunk_tiles;  // per binning chunk: tiles of its pairs
  std::vector<uint8_t> binned;
};

// Projects, sorts and bins g for cam (no pixels yet). Reuses f's buffers. avx512: the projection
// kernel to use (the caller checked the CPU).
void build_frame(const Gaussians& g, const Camera& cam, const RenderOptions& opt, int threads, bool avx512,
                 CpuFrame& f);

}  // namespace prism3d::render::cpu
