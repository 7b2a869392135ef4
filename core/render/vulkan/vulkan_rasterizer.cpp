// Forward and backward orchestration of the Vulkan rasterizer (stages in shaders/vulkan/).
//
// Forward takes two submissions for all the views of a batch together: the projections (their
// per-Gaussian tile counts come back and are prefix-summed here, which sizes the key buffers),
// then binning, the bitonic sort, the tile ranges and the rasterization of each view. Backward is
// one submission. Sums over pixels use float
// atomics, so gradients vary in their last bits from run to run (the images do not).
#include "core/render/vulkan/vulkan_rasterizer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "core/common/error.hpp"
#include "core/render/splat_math.hpp"
#include "core/render/vulkan/vulkan_buffer.hpp"
#include "core/render/vulkan/vulkan_device.hpp"
#include "core/render/vulkan/vulkan_frame.hpp"
#include "core/render/vulkan/vulkan_stages.hpp"

namespace prism3d::render::vulkan {
namespace {

constexpr std::size_t kGaussFloats = 59;  // 3 + 4 + 3 + 1 + 3 + 45 per Gaussian (common.glsl)
constexpr uint32_t kSplatFloats = 12, kScreenGradFloats = 10;

void check_inputs(const Gaussians& g, const Camera& cam, const RenderOptions& opt) {
  check_render_inputs(g, cam, opt);
  if (g.size() >= (std::size_t(1) << 26)) throw Error("render: the Vulkan backend takes fewer than 2^26 Gaussians");
}

// The frame parameters in common.glsl's order.
void write_params(const Camera& cam, const RenderOptions& opt, float* p) {
  const auto c = splat::cast_camera<float>(cam);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) p[3 * r + k] = c.R(r, k);
  for (int k = 0; k < 3; ++k) p[9 + k] = c.t[k], p[12 + k] = c.center[k];
  p[15] = c.fx, p[16] = c.fy, p[17] = c.cx, p[18] = c.cy;
  const splat::FovLimits<float> lim = splat::fov_limits(c);
  p[19] = lim.xp, p[20] = lim.xn, p[21] = lim.yp, p[22] = lim.yn;
  p[23] = opt.near_plane, p[24] = opt.far_plane, p[25] = opt.eps2d, p[26] = float(splat::kLambdaFloor);
  for (int k = 0; k < 3; ++k) p[27 + k] = opt.background[k];
}

StagePush base_push(const VulkanFrame& f) {
  StagePush p;
  p.ref[0] = f.params->address;
  p.ref[1] = f.gauss->address;
  p.n = uint32_t(f.n);
  p.width = uint32_t(f.camera.width), p.height = uint32_t(f.camera.height);
  p.sh_degree = uint32_t(f.options.sh_degree);
  p.tiles_x = f.tiles_x, p.tiles_y = f.tiles_y;
  return p;
}

}  // namespace

VulkanRasterizer::VulkanRasterizer()
    : dev_(Device::shared()),
      pool_(std::make_unique<BufferPool>(dev_)),
      pipelines_(std::make_unique<Pipelines>(dev_)),
      rec_(std::make_unique<Recorder>(*pipelines_)) {}

VulkanRasterizer::~VulkanRasterizer() = default;

std::string VulkanRasterizer::kernels() const { return "vulkan:" + dev_->name(); }

std::shared_ptr<Buffer> VulkanRasterizer::upload(const Gaussians& g) {
  const std::size_t n = g.size();
  std::shared_ptr<Buffer> b = pool_->get(kGaussFloats * n * sizeof(float));
  float* dst = b->data<float>();
  for (const std::vector<float>* v : {&g.means, &g.quats, &g.log_scales, &g.opacity_logits, &g.sh0, &g.sh_rest}) {
    std::memcpy(dst, v->data(), v->size() * sizeof(float));
    dst += v->size();
  }
  return b;
}

// The buffers of one view while it is being rendered (what outlives forward is in the frame).
struct VulkanRasterizer::ViewWork {
  std::shared_ptr<VulkanFrame> f;
  std::shared_ptr<Buffer> rects, counts, offsets, keys_hi, keys_lo, color, alpha;
};

void VulkanRasterizer::forward_views(const std::shared_ptr<Buffer>& gauss, std::size_t n, std::span<const Camera> cams,
                                     const RenderOptions& opt, std::vector<Render>& out) {
  std::vector<ViewWork> views(cams.size());
  // 1. Projection of every view, one submission.
  for (std::size_t v = 0; v < cams.size(); ++v) {
    const Camera& cam = cams[v];
    ViewWork& w = views[v];
    w.f = std::make_shared<VulkanFrame>();
    VulkanFrame& f = *w.f;
    f.camera = cam;
    f.options = opt;
    f.n = n;
    f.tiles_x = uint32_t((cam.width + splat::kTile - 1) / splat::kTile);
    f.tiles_y = uint32_t((cam.height + splat::kTile - 1) / splat::kTile);
    f.gauss = gauss;
    f.params = pool_->get(32 * sizeof(float));
    write_params(cam, opt, f.params->data<float>());
    f.splats = pool_->get(kSplatFloats * n * sizeof(float));
    w.rects = pool_->get(4 * n * sizeof(uint32_t));
    w.counts = pool_->get(n * sizeof(uint32_t));
    w.offsets = pool_->get(n * sizeof(uint32_t));
    StagePush pp = base_push(f);
    pp.ref[2] = f.splats->address, pp.ref[3] = w.rects->address, pp.ref[4] = w.counts->address;
    rec_->dispatch_1d(Stage::kProjectForward, pp, n);
  }
  rec_->submit_and_wait();

  // 2. Per view: the exclusive prefix sum of the tile counts (each Gaussian's first key) sizes the
  // keys; then binning, sort, tile ranges and rasterization of every view, one submission.
  for (ViewWork& w : views) {
    VulkanFrame& f = *w.f;
    const StagePush base = base_push(f);
    const std::size_t n_tiles = std::size_t(f.tiles_x) * f.tiles_y;
    const std::size_t np = std::size_t(f.camera.width) * f.camera.height;
    const uint32_t* cnt = w.counts->data<uint32_t>();
    uint32_t* off = w.offsets->data<uint32_t>();
    uint64_t total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      off[i] = uint32_t(total);
      total += cnt[i];
    }
    if (total >= (uint64_t(1) << 31)) throw Error("render: more than 2^31 tile intersections for the Vulkan backend");
    f.n_isect = uint32_t(total);
    const uint64_t sorted = std::bit_ceil(std::max<uint64_t>(total, 1));
    w.keys_hi = pool_->get(sorted * sizeof(uint32_t));
    w.keys_lo = pool_->get(sorted * sizeof(uint32_t));
    f.values = pool_->get(sorted * sizeof(uint32_t));
    f.ranges = pool_->get(2 * n_tiles * sizeof(uint32_t));
    rec_->fill(*w.keys_hi, 0xffffffffu);
    rec_->fill(*w.keys_lo, 0xffffffffu);
    rec_->fill(*f.values, 0xffffffffu);
    rec_->fill(*f.ranges, 0u);
    rec_->barrier();
    StagePush pe = base;
    pe.ref[2] = f.splats->address, pe.ref[3] = w.rects->address, pe.ref[4] = w.counts->address;
    pe.ref[5] = w.offsets->address, pe.ref[6] = w.keys_hi->address, pe.ref[7] = w.keys_lo->address;
    pe.ref[8] = f.values->address;
    rec_->dispatch_1d(Stage::kEmitKeys, pe, n);
    rec_->barrier();
    if (total > 1) {
      StagePush ps = base;
      ps.ref[6] = w.keys_hi->address, ps.ref[7] = w.keys_lo->address, ps.ref[8] = f.values->address;
      ps.n = uint32_t(sorted);
      auto global_step = [&](uint64_t k, uint64_t j) {
        ps.u0 = uint32_t(k), ps.u1 = uint32_t(j);
        rec_->dispatch_1d(Stage::kBitonicSort, ps, sorted);
        rec_->barrier();
      };
      // Blocks of 512: the steps with j <= 256 run in shared memory (bitonic_local.comp).
      auto local_steps = [&](uint64_t k) {
        ps.u0 = uint32_t(k);
        rec_->dispatch_1d(Stage::kBitonicLocal, ps, sorted / 2);  // one 256-wide group per block
        rec_->barrier();
      };
      if (sorted < 512) {
        for (uint64_t k = 2; k <= sorted; k <<= 1)
          for (uint64_t j = k >> 1; j > 0; j >>= 1) global_step(k, j);
      } else {
        local_steps(0);
        for (uint64_t k = 1024; k <= sorted; k <<= 1) {
          for (uint64_t j = k >> 1; j >= 512; j >>= 1) global_step(k, j);
          local_steps(k);
        }
      }
    }
    StagePush pr = base;
    pr.ref[5] = f.ranges->address, pr.ref[6] = w.keys_hi->address;
    pr.n = f.n_isect;
    rec_->dispatch_1d(Stage::kTileRanges, pr, total);
    rec_->barrier();

    w.color = pool_->get(3 * np * sizeof(float));
    w.alpha = pool_->get(np * sizeof(float));
    f.depth = pool_->get(np * sizeof(float));
    f.t_final = pool_->get(np * sizeof(float));
    f.n_contrib = pool_->get(np * sizeof(uint32_t));
    StagePush pf = base;
    pf.ref[2] = f.splats->address, pf.ref[3] = f.values->address, pf.ref[4] = f.ranges->address;
    pf.ref[5] = w.color->address, pf.ref[6] = w.alpha->address, pf.ref[7] = f.depth->address;
    pf.ref[8] = f.t_final->address, pf.ref[9] = f.n_contrib->address;
    rec_->dispatch(Stage::kRasterForward, pf, f.tiles_x, f.tiles_y);
    rec_->barrier();
  }
  rec_->submit_and_wait();

  // 3. The images back to the host.
  out.resize(cams.size());
  for (std::size_t v = 0; v < cams.size(); ++v) {
    ViewWork& w = views[v];
    const std::size_t np = std::size_t(w.f->camera.width) * w.f->camera.height;
    Render& r = out[v];
    r.width = w.f->camera.width, r.height = w.f->camera.height;
    r.color.assign(w.color->data<float>(), w.color->data<float>() + 3 * np);
    r.alpha.assign(w.alpha->data<float>(), w.alpha->data<float>() + np);
    r.depth.assign(w.f->depth->data<float>(), w.f->depth->data<float>() + np);
    w.f->t_final_host.assign(w.f->t_final->data<float>(), w.f->t_final->data<float>() + np);
    r.state = std::move(w.f);
  }
}

Render VulkanRasterizer::forward(const Gaussians& g, const Camera& cam, const RenderOptions& opt) {
  check_inputs(g, cam, opt);
  std::vector<Render> out;
  forward_views(upload(g), g.size(), std::span<const Camera>(&cam, 1), opt, out);
  return std::move(out.front());
}

std::vector<Render> VulkanRasterizer::forward_batch(const Gaussians& g, std::span<const Camera> cams,
                                                    const RenderOptions& opt) {
  std::vector<Render> out;
  forward_batch_into(g, cams, opt, out);
  return out;
}

void VulkanRasterizer::forward_batch_into(const Gaussians& g, std::span<const Camera> cams, const RenderOptions& opt,
                                          std::vector<Render>& out) {
  for (const Camera& c : cams) check_inputs(g, c, opt);
  out.resize(cams.size());
  for (Render& r : out) r.state.reset();
  forward_views(upload(g), g.size(), cams, opt, out);
}

BackwardResult VulkanRasterizer::backward(const Gaussians& g, const Camera& cam, const RenderOptions& opt,
                                          const Render& fwd, const RenderGradIn& gin, GaussianGrads& grads,
                                          ScreenStats* stats) {
  const auto* f = dynamic_cast<const VulkanFrame*>(fwd.state.get());
  if (!f) throw Error("render: backward needs the state of a VulkanRasterizer forward");
  if (grads.size() != g.size() || f->n != g.size()) throw Error("render: gradient buffer has the wrong size");
  const std::size_t n = f->n;
  const std::size_t np = std::size_t(f->camera.width) * f->camera.height;

  std::shared_ptr<Buffer> grad_in = pool_->get(5 * np * sizeof(float));
  float* gi = grad_in->data<float>();
  uint32_t flags = 0;
  if (gin.d_color) std::memcpy(gi, gin.d_color, 3 * np * sizeof(float)), flags |= 1;
  if (gin.d_alpha) std::memcpy(gi + 3 * np, gin.d_alpha, np * sizeof(float)), flags |= 2;
  if (gin.d_depth) std::memcpy(gi + 4 * np, gin.d_depth, np * sizeof(float)), flags |= 4;
  std::shared_ptr<Buffer> screen = pool_->get(kScreenGradFloats * n * sizeof(float));
  std::shared_ptr<Buffer> out = pool_->get(kGaussFloats * n * sizeof(float));
  std::shared_ptr<Buffer> pose = pool_->get(6 * n * sizeof(float));
  std::shared_ptr<Buffer> st = pool_->get(2 * n * sizeof(float));

  const StagePush base = base_push(*f);
  rec_->fill(*screen, 0u);
  rec_->barrier();
  StagePush pr = base;
  pr.ref[2] = f->splats->address, pr.ref[3] = f->values->address, pr.ref[4] = f->ranges->address;
  pr.ref[5] = f->t_final->address, pr.ref[6] = f->n_contrib->address, pr.ref[7] = grad_in->address;
  pr.ref[8] = f->depth->address, pr.ref[9] = screen->address;
  pr.u0 = flags;
  rec_->dispatch(Stage::kRasterBackward, pr, f->tiles_x, f->tiles_y);
  rec_->barrier();
  StagePush pp = base;
  pp.ref[2] = screen->address, pp.ref[3] = out->address, pp.ref[4] = pose->address, pp.ref[5] = st->address;
  rec_->dispatch_1d(Stage::kProjectBackward, pp, n);
  rec_->submit_and_wait();

  const float* src = out->data<float>();
  for (std::vector<float>* v :
       {&grads.means, &grads.quats, &grads.log_scales, &grads.opacity_logits, &grads.sh0, &grads.sh_rest}) {
    for (float& x : *v) x += *src++;
  }
  BackwardResult res;
  const float* ps = pose->data<float>();
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 6; ++k) res.d_pose[k] += ps[6 * i + k];
  if (gin.d_color) {
    Eigen::Vector3d bg = Eigen::Vector3d::Zero();
    for (std::size_t p = 0; p < np; ++p)
      for (int ch = 0; ch < 3; ++ch) bg[ch] += double(f->t_final_host[p]) * gin.d_color[3 * p + ch];
    res.d_background = bg.cast<float>();
  }
  if (stats) {
    if (stats->mean2d_grad_norm.size() != n) {
      stats->mean2d_grad_norm.assign(n, 0.0f);
      stats->visible_count.assign(n, 0);
      stats->max_radius.assign(n, 0.0f);
    }
    const float* s = st->data<float>();
    for (std::size_t i = 0; i < n; ++i) {
      if (!(s[2 * i] > 0.f)) continue;
      stats->visible_count[i] += 1;
      stats->max_radius[i] = std::max(stats->max_radius[i], s[2 * i]);
      stats->mean2d_grad_norm[i] += s[2 * i + 1];
    }
  }
  return res;
}

bool gpu_available() {
  for (const DeviceCandidate& d : Device::candidates())
    if (d.kind != DeviceKind::kCpu && missing_features(d).empty()) return true;
  return false;
}

}  // namespace prism3d::render::vulkan
