// Projection, depth sort and tile binning of the fast CPU rasterizer.
//
// Binning is exact with respect to the compositing rule: a Gaussian is listed in a tile when
// the tile lies in its 3-sigma tile rectangle (docs/method.md#tile-binning) AND some pixel centre of the tile
// can reach alpha >= 1/255, i.e. sigma <= ln(255 o) (up to a small conservative margin); tiles
// where that cannot happen would only contribute skipped Gaussians. Sorting once globally by
// (depth, index) and filling tiles in that order gives depth-sorted tile lists without a
// per-tile sort.
#include "core/render/cpu/cpu_frame.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace prism3d::render::cpu {
namespace {

// Stable LSD radix sort of ids by a positive float key (bit patterns sort like the values).
// The keys travel with the ids (key << 32 | id), so every pass streams instead of looking the
// key up at random.
void radix_sort_by_key(std::vector<uint32_t>& ids, std::vector<uint64_t>& a, std::vector<uint64_t>& b,
                       const std::vector<uint32_t>& key_of_id) {
  a.resize(ids.size()), b.resize(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) a[k] = uint64_t(key_of_id[ids[k]]) << 32 | ids[k];
  constexpr int kBits = 11, kBuckets = 1 << kBits;
  for (int shift = 32; shift < 64; shift += kBits) {
    uint32_t count[kBuckets + 1] = {};
    for (uint64_t v : a) ++count[((v >> shift) & (kBuckets - 1)) + 1];
    for (int bk = 0; bk < kBuckets; ++bk) count[bk + 1] += count[bk];
    for (uint64_t v : a) b[count[(v >> shift) & (kBuckets - 1)]++] = v;
    a.swap(b);
  }
  for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = uint32_t(a[k]);
}

using TileSpan = CpuFrame::TileSpan;

}  // namespace

void build_frame(const Gaussians& g, const Camera& cam, const RenderOptions& opt, int threads, bool avx512,
                 CpuFrame& f) {
  const std::size_t n = g.size();
  f.camera = cam;
  f.options = opt;
  f.tiles_x = (cam.width + splat::kTile - 1) / splat::kTile;
  f.tiles_y = (cam.height + splat::kTile - 1) / splat::kTile;
  f.splats.resize(n);
  f.saved.resize((n + kProjectLanes - 1) / kProjectLanes);
  f.visible.assign(n, 0);
  f.radius.assign(n, 0.f);
  f.depth_key.resize(n);
  f.span.resize(n);
  f.binned.assign(n, 0);
  auto& depth_key = f.depth_key;
  auto& span = f.span;
  auto& binned = f.binned;
  const auto c = splat::cast_camera<float>(cam);
  const float log255 = std::log(255.f);

  ProjectIn pin;
  pin.means = g.means.data(), pin.quats = g.quats.data(), pin.log_scales = g.log_scales.data();
  pin.opacity_logits = g.opacity_logits.data(), pin.sh0 = g.sh0.data(), pin.sh_rest = g.sh_rest.data();
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) pin.R[3 * r + k] = c.R(r, k);
    pin.t[r] = c.t[r], pin.center[r] = c.center[r];
  }
  pin.fx = c.fx, pin.fy = c.fy, pin.cx = c.cx, pin.cy = c.cy;
  pin.width = float(c.width), pin.height = float(c.height);
  const splat::FovLimits<float> lim = splat::fov_limits(c);
  pin.lim_xp = lim.xp, pin.lim_xn = lim.xn, pin.lim_yp = lim.yp, pin.lim_yn = lim.yn;
  pin.near_plane = opt.near_plane, pin.far_plane = opt.far_plane, pin.eps2d = opt.eps2d;
  pin.lambda_floor = float(splat::kLambdaFloor);
  pin.sh_degree = opt.sh_degree;
  const std::size_t n_blocks = (n + kProjectLanes - 1) / kProjectLanes;

  // Dynamic: on a shared machine a preempted thread must not hold up the other's static share.
#pragma omp parallel for num_threads(threads) schedule(dynamic, 64)
  for (std::size_t blk = 0; blk < n_blocks; ++blk) {
    const std::size_t i0 = blk * kProjectLanes;
    const int count = int(std::min<std::size_t>(kProjectLanes, n - i0));
    ProjectLanes pl;
    if (avx512)
      project_block_avx512(pin, i0, count, pl);
    else
      project_block_avx2(pin, i0, count, pl);
    {  // What backward reads (projection_backward's inputs), as whole lane rows.
      BackwardSaved& sv = f.saved[blk];
      auto row = [](float* dst, const float* src) { std::memcpy(dst, src, sizeof(float) * kProjectLanes); };
      row(sv.p[0], pl.px), row(sv.p[1], pl.py), row(sv.p[2], pl.pz);
      for (int k = 0; k < 9; ++k) row(sv.rot[k], pl.rot[k]);
      for (int k = 0; k < 3; ++k) row(sv.scale[k], pl.scale[k]), row(sv.conic[k], pl.conic[k]);
      for (int k = 0; k < 6; ++k) row(sv.cov[k], pl.cov_cam[k]);
      row(sv.j00, pl.j00), row(sv.j02, pl.j02), row(sv.j11, pl.j11), row(sv.j12, pl.j12);
      row(sv.tx, pl.tx), row(sv.ty, pl.ty), row(sv.opacity, pl.opacity);
      for (int l = 0; l < kProjectLanes; ++l) {
        sv.clamp_x[l] = float((pl.clamp_x >> l) & 1u), sv.clamp_y[l] = float((pl.clamp_y >> l) & 1u);
        for (int ch = 0; ch < 3; ++ch) sv.positive[ch][l] = pl.color[ch][l] > 0.f ? 1.f : 0.f;
      }
    }
    for (uint32_t bits = pl.valid; bits != 0; bits &= bits - 1) {
      const int l = __builtin_ctz(bits);
      const std::size_t i = i0 + std::size_t(l);
      // The tile rectangle of project() (docs/method.md#tile-binning).
      const float mx = pl.mean2d[0][l], my = pl.mean2d[1][l], r = pl.radius[l];
      int tile_min[2], tile_max[2];
      splat::tile_rect(mx, my, r, c.width, c.height, tile_min, tile_max);
      if (tile_min[0] >= tile_max[0] || tile_min[1] >= tile_max[1]) continue;
      f.visible[i] = 1;
      f.radius[i] = r;
      const float o = pl.opacity[l];
      const float tau = std::log(o) + log255;  // sigma <= tau  <=>  o e^-sigma >= 1/255
      if (!(tau > 0.f)) continue;
      Splat& s = f.splats[i];
      s.mx = mx, s.my = my;
      s.a = pl.conic[0][l], s.b = pl.conic[1][l], s.c = pl.conic[2][l];
      s.opacity = o;
      const float c0 = pl.color[0][l], c1 = pl.color[1][l], c2 = pl.color[2][l];
      s.r = std::max(c0, 0.f), s.g = std::max(c1, 0.f), s.bl = std::max(c2, 0.f);
      s.positive = float((c0 > 0.f ? 1 : 0) | (c1 > 0.f ? 2 : 0) | (c2 > 0.f ? 4 : 0));
      s.z = pl.pz[l];
      // Extents of {sigma <= tau}: sqrt(2 tau Sigma_yy), with a margin for rounding.
      s.ext_y = std::sqrt(2.f * tau * pl.cov2d[2][l]) * 1.001f + 0.01f;
      const float ext_x = std::sqrt(2.f * tau * pl.cov2d[0][l]) * 1.001f + 0.01f;
      TileSpan sp;
      sp.tx0 = std::max(tile_min[0], int(std::ceil((s.mx - ext_x - 15.5f) / 16.f)));
      sp.tx1 = std::min(tile_max[0], int(std::floor((s.mx + ext_x - 0.5f) / 16.f)) + 1);
      sp.ty0 = std::max(tile_min[1], int(std::ceil((s.my - s.ext_y - 15.5f) / 16.f)));
      sp.ty1 = std::min(tile_max[1], int(std::floor((s.my + s.ext_y - 0.5f) / 16.f)) + 1);
      if (sp.tx0 >= sp.tx1 || sp.ty0 >= sp.ty1) continue;
      span[i] = sp;
      s.tau = tau;
      uint32_t key;
      std::memcpy(&key, &s.z, 4);
      depth_key[i] = key;
      binned[i] = 1;
    }
  }

  auto& order = f.order;
  order.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (binned[i]) order.push_back(uint32_t(i));
  radix_sort_by_key(order, f.sort_a, f.sort_b, depth_key);

  // The tiles of one splat, in raster order, that its region {sigma <= tau} reaches (tau with a
  // margin for rounding). Per band of tile rows the region's x-extent is one interval: its left
  // end is at the band row closest to the region's leftmost point, its right end likewise, so one
  // interval per band (not one ellipse test per tile) decides the tiles.
  const int W = cam.width, H = cam.height;
  auto for_each_tile = [&](uint32_t id, auto&& fn) {
    const Splat& s = f.splats[id];
    const TileSpan& sp = span[id];
    if (sp.tx1 - sp.tx0 == 1 && sp.ty1 - sp.ty0 == 1) {
      fn(sp.ty0 * f.tiles_x + sp.tx0);
      return;
    }
    const float tau = s.tau * 1.0001f + 1e-4f;
    const float det = s.a * s.c - s.b * s.b;  // > 0: the conic is positive definite
    if (!(det > 0.f)) {
      for (int ty = sp.ty0; ty < sp.ty1; ++ty)
        for (int tx = sp.tx0; tx < sp.tx1; ++tx) fn(ty * f.tiles_x + tx);
      return;
    }
    const float inv_a = 1.f / s.a, ba = s.b * inv_a;
    const float ext_x = std::sqrt(2.f * tau * s.c / det);
    // Rows of the leftmost (dx = +ext_x) and rightmost points: dy = -b dx / c, y = my - dy.
    const float y_left = s.my + s.b * ext_x / s.c, y_right = s.my - s.b * ext_x / s.c;
    const float margin = 0.01f + 1e-4f * (ext_x + std::abs(s.mx));
    auto x_at = [&](float py, float sign, float& x) {
      const float dy = s.my - py;
      const float disc = dy * dy * (s.b * s.b - s.a * s.c) + 2.f * s.a * tau;
      if (disc < 0.f) return false;
      x = s.mx + ba * dy + sign * std::sqrt(disc) * inv_a;
      return true;
    };
    for (int ty = sp.ty0; ty < sp.ty1; ++ty) {
      const float y0 = ty * 16 + 0.5f, y1 = std::min(ty * 16 + 15, H - 1) + 0.5f;
      float xl, xr;
      if (!x_at(std::clamp(y_left, y0, y1), -1.f, xl)) continue;
      if (!x_at(std::clamp(y_right, y0, y1), 1.f, xr)) continue;
      xl -= margin, xr += margin;
      for (int tx = sp.tx0; tx < sp.tx1; ++tx) {
        const float x0 = tx * 16 + 0.5f, x1 = std::min(tx * 16 + 15, W - 1) + 0.5f;
        if (x1 >= xl && x0 <= xr) fn(ty * f.tiles_x + tx);
      }
    }
  };

  // Binning in contiguous chunks of the depth order: per-chunk tile counts give every chunk its
  // own write cursors, so the lists come out in depth order whatever the number of chunks.
  const int n_tiles = f.tiles_x * f.tiles_y;
  // More chunks than threads, taken dynamically: the front of the depth order holds the
  // near, large splats, so equal-length chunks carry very unequal work.
  const int n_chunks = threads <= 1 ? 1 : 8 * threads;
  const std::size_t n_order = order.size();
  auto chunk_begin = [&](int k) { return n_order * std::size_t(k) / std::size_t(n_chunks); };
  f.chunk_counts.assign(std::size_t(n_chunks) * n_tiles, 0);
  f.g_offsets.assign(n + 1, 0);
  // The counting pass records each chunk's (Gaussian, tile) pairs in order, so the filling
  // pass replays them instead of repeating the ellipse tests.
  if (f.chunk_tiles.size() < std::size_t(n_chunks)) f.chunk_tiles.resize(n_chunks);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int k = 0; k < n_chunks; ++k) {
    uint32_t* cnt = f.chunk_counts.data() + std::size_t(k) * n_tiles;
    std::vector<uint32_t>& tiles = f.chunk_tiles[k];
    tiles.clear();
    const std::size_t o_end = chunk_begin(k + 1);
    for (std::size_t o = chunk_begin(k); o < o_end; ++o) {
      // The depth order visits the records in random memory order: fetch ahead.
      if (o + 8 < o_end) {
        __builtin_prefetch(&f.splats[order[o + 8]]);
        __builtin_prefetch(&span[order[o + 8]]);
      }
      const uint32_t id = order[o];
      const std::size_t before = tiles.size();
      for_each_tile(id, [&](int t) { ++cnt[t], tiles.push_back(uint32_t(t)); });
      f.g_offsets[id + 1] = uint32_t(tiles.size() - before);
    }
  }
  f.tile_offsets.assign(n_tiles + 1, 0);
  for (int t = 0; t < n_tiles; ++t) {
    uint32_t run = f.tile_offsets[t];
    for (int k = 0; k < n_chunks; ++k) {
      uint32_t& cnt = f.chunk_counts[std::size_t(k) * n_tiles + t];
      const uint32_t c = cnt;
      cnt = run;  // becomes the chunk's cursor
      run += c;
    }
    f.tile_offsets[t + 1] = run;
  }
  for (std::size_t i = 0; i < n; ++i) f.g_offsets[i + 1] += f.g_offsets[i];
  const uint32_t n_isect = f.tile_offsets[n_tiles];
  f.tile_list.resize(n_isect);
  f.list_to_g.resize(n_isect);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int k = 0; k < n_chunks; ++k) {
    uint32_t* cursor = f.chunk_counts.data() + std::size_t(k) * n_tiles;
    const uint32_t* tiles = f.chunk_tiles[k].data();
    std::size_t q = 0;
    const std::size_t o_end = chunk_begin(k + 1);
    for (std::size_t o = chunk_begin(k); o < o_end; ++o) {
      if (o + 8 < o_end) __builtin_prefetch(&f.g_offsets[order[o + 8]]);
      const uint32_t id = order[o];
      for (uint32_t j = f.g_offsets[id]; j < f.g_offsets[id + 1]; ++j) {
        const uint32_t slot = cursor[tiles[q++]]++;
        f.tile_list[slot] = id;
        f.list_to_g[slot] = j;
      }
    }
  }
}

}  // namespace prism3d::render::cpu
