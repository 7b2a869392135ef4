// Forward and backward orchestration of the fast CPU rasterizer (kernels in tile_kernels.inl).
//
// Determinism: every tile writes its own pixels and its own per-(tile, Gaussian) gradient slots;
// each Gaussian then sums its slots in tile order, and the pose and background gradients are
// summed over fixed-size blocks in index order. Nothing depends on which thread ran what, so
// results are bitwise identical for any thread count.
#include "core/render/cpu/cpu_rasterizer.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/common/error.hpp"
#include "core/render/cpu/cpu_frame.hpp"

namespace prism3d::render {

bool cpu_has_avx512() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
}

// Frames handed out in Render::state come back here when the last Render holding them dies.
struct CpuRasterizer::FramePool {
  static constexpr std::size_t kKeep = 32;
  std::mutex mutex;
  std::vector<std::unique_ptr<cpu::CpuFrame>> free;
};

namespace {
std::shared_ptr<cpu::CpuFrame> acquire_frame(const std::shared_ptr<CpuRasterizer::FramePool>& pool);
}

CpuRasterizer::CpuRasterizer(int threads, CpuIsa isa)
    : threads_(threads > 0 ? threads : std::max(1, omp_get_num_procs())),
      avx512_(isa != CpuIsa::kAvx2 && cpu_has_avx512()),
      pool_(std::make_shared<FramePool>()) {}

namespace {

using cpu::CpuFrame;

std::shared_ptr<cpu::CpuFrame> acquire_frame(const std::shared_ptr<CpuRasterizer::FramePool>& pool) {
  std::unique_ptr<CpuFrame> f;
  {
    std::lock_guard<std::mutex> lock(pool->mutex);
    if (!pool->free.empty()) {
      f = std::move(pool->free.back());
      pool->free.pop_back();
    }
  }
  if (!f) f = std::make_unique<CpuFrame>();
  std::weak_ptr<CpuRasterizer::FramePool> weak = pool;
  return std::shared_ptr<CpuFrame>(f.release(), [weak](CpuFrame* p) {
    std::unique_ptr<CpuFrame> owned(p);
    if (auto pl = weak.lock()) {
      std::lock_guard<std::mutex> lock(pl->mutex);
      if (pl->free.size() < CpuRasterizer::FramePool::kKeep) pl->free.push_back(std::move(owned));
    }
  });
}

cpu::TileJob tile_job(const CpuFrame& f, int t) {
  cpu::TileJob job;
  job.splats = f.splats.data();
  job.list = f.tile_list.data() + f.tile_offsets[t];
  job.count = int(f.tile_offsets[t + 1] - f.tile_offsets[t]);
  const int tx = t % f.tiles_x, ty = t / f.tiles_x;
  job.x0 = tx * splat::kTile, job.y0 = ty * splat::kTile;
  job.w = std::min(splat::kTile, f.camera.width - job.x0);
  job.h = std::min(splat::kTile, f.camera.height - job.y0);
  for (int ch = 0; ch < 3; ++ch) job.bg[ch] = f.options.background[ch];
  return job;
}

// Fills `out` (its buffers reused when the size matches; every pixel is written).
void rasterize(std::shared_ptr<CpuFrame> f, int threads, bool avx512, Render& out) {
  const int w = f->camera.width, h = f->camera.height;
  const std::size_t np = std::size_t(w) * h;
  out.width = w, out.height = h;
  out.color.resize(3 * np), out.alpha.resize(np), out.depth.resize(np);
  f->t_final.resize(np), f->n_contrib.resize(np);
  cpu::TileImages img{w, out.color.data(), out.alpha.data(), out.depth.data(), f->t_final.data(), f->n_contrib.data()};
  const int n_tiles = f->tiles_x * f->tiles_y;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int t = 0; t < n_tiles; ++t) {
    const cpu::TileJob job = tile_job(*f, t);
    if (avx512)
      cpu::forward_tile_avx512(job, img);
    else
      cpu::forward_tile_avx2(job, img);
  }
  out.state = std::move(f);
}

}  // namespace

Render CpuRasterizer::forward(const Gaussians& g, const Camera& cam, const RenderOptions& opt) {
  check_render_inputs(g, cam, opt);
  auto f = acquire_frame(pool_);
  cpu::build_frame(g, cam, opt, threads_, avx512_, *f);
  Render out;
  rasterize(std::move(f), threads_, avx512_, out);
  return out;
}

// The n virtual views of one exposure differ by a few millimetres, but exact results forbid
// reusing another view's sort or tile lists (an order swap or a tile-edge crossing changes
// pixels). What is shared: the scene validation, the recycled frame buffers, and the threads,
// which here take whole views (one view per thread, each view serial) instead of tiles, so
// the serial parts of a view (sort, prefix sums) overlap and no barrier runs per view. Each
// image is bitwise the one forward() gives, as forward() is thread-count independent.
std::vector<Render> CpuRasterizer::forward_batch(const Gaussians& g, std::span<const Camera> cams,
                                                 const RenderOptions& opt) {
  std::vector<Render> out;
  forward_batch_into(g, cams, opt, out);
  return out;
}

void CpuRasterizer::forward_batch_into(const Gaussians& g, std::span<const Camera> cams, const RenderOptions& opt,
                                       std::vector<Render>& out) {
  for (const Camera& c : cams) check_render_inputs(g, c, opt);
  out.resize(cams.size());
  for (Render& r : out) r.state.reset();  // back to the pool before it hands frames out again
  std::vector<std::shared_ptr<CpuFrame>> frames(cams.size());
  for (auto& f : frames) f = acquire_frame(pool_);
  const int n_views = int(cams.size());
  if (n_views < 2 || threads_ < 2) {
    for (int k = 0; k < n_views; ++k) {
      cpu::build_frame(g, cams[k], opt, threads_, avx512_, *frames[k]);
      rasterize(std::move(frames[k]), threads_, avx512_, out[k]);
    }
    return;
  }
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (int k = 0; k < n_views; ++k) {
    cpu::build_frame(g, cams[k], opt, 1, avx512_, *frames[k]);
    rasterize(std::move(frames[k]), 1, avx512_, out[k]);
  }
}

BackwardResult CpuRasterizer::backward(const Gaussians& g, const Camera& cam, const RenderOptions& opt,
                                       const Render& fwd, const RenderGradIn& gin, GaussianGrads& grads,
                                       ScreenStats* stats) {
  const auto* f = dynamic_cast<const CpuFrame*>(fwd.state.get());
  if (!f) throw Error("render: backward needs the state of a CpuRasterizer forward");
  if (grads.size() != g.size()) throw Error("render: gradient buffer has the wrong size");
  const std::size_t n = g.size();
  const int n_tiles = f->tiles_x * f->tiles_y;
  const int w = cam.width;
  slots_.resize(std::size_t(f->tile_list.size()) * cpu::kSlotFloats);
  tile_bg_.assign(3 * std::size_t(n_tiles), 0.0);
  std::vector<float>& slots = slots_;
  std::vector<double>& tile_bg = tile_bg_;
  // The kernels only read the images through these pointers.
  cpu::TileImages img{w,
                      nullptr,
                      nullptr,
                      const_cast<float*>(fwd.depth.data()),
                      const_cast<float*>(f->t_final.data()),
                      const_cast<int32_t*>(f->n_contrib.data())};
  const cpu::TileGradIn tgin{gin.d_color, gin.d_alpha, gin.d_depth, fwd.depth.data()};
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (int t = 0; t < n_tiles; ++t) {
    const cpu::TileJob job = tile_job(*f, t);
    // Each Gaussian's slots are written next to each other, so the reduction below streams.
    cpu::TileGradOut out{slots.data(), f->list_to_g.data() + f->tile_offsets[t], {}};
    if (avx512_)
      cpu::backward_tile_avx512(job, img, tgin, out);
    else
      cpu::backward_tile_avx2(job, img, tgin, out);
    for (int ch = 0; ch < 3; ++ch) tile_bg[3 * t + ch] = out.d_bg[ch];
  }

  BackwardResult res;
  Eigen::Vector3d d_bg = Eigen::Vector3d::Zero();
  for (int t = 0; t < n_tiles; ++t)
    for (int ch = 0; ch < 3; ++ch) d_bg[ch] += tile_bg[3 * t + ch];
  res.d_background = d_bg.cast<float>();

  if (stats && stats->mean2d_grad_norm.size() != n) {
    stats->mean2d_grad_norm.assign(n, 0.0f);
    stats->visible_count.assign(n, 0);
    stats->max_radius.assign(n, 0.0f);
  }
  const auto c = splat::cast_camera<float>(cam);
  cpu::ProjectBackwardUniform pu;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) pu.R[3 * r + k] = c.R(r, k);
    pu.center[r] = c.center[r];
  }
  pu.fx = c.fx, pu.fy = c.fy, pu.sh_degree = opt.sh_degree;
  const int n_rest = 3 * (splat::sh_coeffs(opt.sh_degree) - 1);  // SH rest floats in use
  const bool avx512 = avx512_;
  constexpr std::size_t kBlock = 1024;  // a multiple of kProjectLanes
  const std::size_t n_blocks = (n + kBlock - 1) / kBlock;
  std::vector<Eigen::Matrix<double, 6, 1>> block_pose(n_blocks, Eigen::Matrix<double, 6, 1>::Zero());
  // Per 16 consecutive Gaussians: sum each one's slots, gather its parameters into SIMD lanes,
  // run the lane-parallel projection backward on what forward saved, scatter the gradients.
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
  for (std::size_t blk = 0; blk < n_blocks; ++blk) {
    Eigen::Matrix<double, 6, 1> acc = Eigen::Matrix<double, 6, 1>::Zero();
    cpu::ProjectBackwardLanes lanes;
    const std::size_t end = std::min(n, (blk + 1) * kBlock);
    for (std::size_t i0 = blk * kBlock; i0 < end; i0 += cpu::kProjectLanes) {
      // The SH rows (read, and their gradients read and written) are the bulk of the memory
      // traffic here and compete with a dozen other streams: fetch the next group's ahead.
      if (i0 + 2 * cpu::kProjectLanes <= end) {
        const std::size_t r0 = std::size_t(kShRestCoeffs) * 3 * (i0 + cpu::kProjectLanes);
        for (int b = 0; b < kShRestCoeffs * 3 * cpu::kProjectLanes; b += 16) {
          __builtin_prefetch(&g.sh_rest[r0 + b]);
          __builtin_prefetch(&grads.sh_rest[r0 + b], 1);
        }
      }
      uint32_t active = 0;
      for (int l = 0; l < cpu::kProjectLanes; ++l) {
        const std::size_t i = i0 + std::size_t(l);
        lanes.active[l] = 0.f;
        if (i >= end || !f->visible[i]) continue;
        if (stats) {
          stats->visible_count[i] += 1;
          stats->max_radius[i] = std::max(stats->max_radius[i], f->radius[i]);
        }
        const uint32_t j0 = f->g_offsets[i], j1 = f->g_offsets[i + 1];
        if (j0 == j1) continue;
        float sg[cpu::kSlotFloats] = {};
        for (uint32_t j = j0; j < j1; ++j) {
          const float* sl = slots.data() + std::size_t(j) * cpu::kSlotFloats;
          for (int k = 0; k < cpu::kSlotFloats; ++k) sg[k] += sl[k];
        }
        for (int k = 0; k < cpu::kSlotFloats; ++k) lanes.sg[k][l] = sg[k];
        for (int k = 0; k < 3; ++k) lanes.mean[k][l] = g.means[3 * i + k];
        for (int k = 0; k < 4; ++k) lanes.quat[k][l] = g.quats[4 * i + k];
        const float* fr = &g.sh_rest[std::size_t(kShRestCoeffs) * 3 * i];
        for (int k = 0; k < n_rest; ++k) lanes.sh_rest[k][l] = fr[k];
        if (stats) stats->mean2d_grad_norm[i] += std::hypot(sg[0], sg[1]);
        lanes.active[l] = 1.f;
        active |= 1u << l;
      }
      if (!active) continue;
      const cpu::BackwardSaved& sv = f->saved[i0 / cpu::kProjectLanes];
      if (avx512)
        cpu::project_backward_block_avx512(pu, sv, lanes);
      else
        cpu::project_backward_block_avx2(pu, sv, lanes);
      for (uint32_t bits = active; bits != 0; bits &= bits - 1) {
        const int l = __builtin_ctz(bits);
        const std::size_t i = i0 + std::size_t(l);
        for (int k = 0; k < 3; ++k) {
          grads.means[3 * i + k] += lanes.g_mean[k][l];
          grads.log_scales[3 * i + k] += lanes.g_log_scale[k][l];
          grads.sh0[3 * i + k] += lanes.g_sh0[k][l];
        }
        for (int k = 0; k < 4; ++k) grads.quats[4 * i + k] += lanes.g_quat[k][l];
        grads.opacity_logits[i] += lanes.g_opacity[l];
        float* gr = &grads.sh_rest[std::size_t(kShRestCoeffs) * 3 * i];
        for (int k = 0; k < n_rest; ++k) gr[k] += lanes.g_sh_rest[k][l];
      }
      for (int k = 0; k < 6; ++k) acc[k] += lanes.pose[k];
    }
    block_pose[blk] = acc;
  }
  for (const auto& p : block_pose) res.d_pose += p;
  return res;
}

}  // namespace prism3d::render
