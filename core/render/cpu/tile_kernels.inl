// Per-tile forward and backward compositing (docs/method.md#compositing, #backward), written once against a small
// SIMD trait `V` (lanes of one tile row) and instantiated for AVX2 and AVX-512 by the two
// tile_kernels_*.cpp files. Included inside an anonymous namespace; needs tile_job.hpp.
//
// Loop order: Gaussian outer, pixel chunks inner, so per-Gaussian setup is paid once per tile
// and only the rows its alpha >= 1/255 region can reach are visited. The per-pixel state lives
// in small stack arrays (L1). Backward recomputes alpha exactly as forward does (same
// instructions), walking the list back to front and un-compositing T by division.

constexpr float kMaxAlphaF = float(splat::kMaxAlpha);
constexpr float kMinAlphaF = float(splat::kMinAlpha);
constexpr float kTStopF = float(splat::kTransmittanceStop);
constexpr float kMinDepthAlphaF = float(splat::kMinDepthAlpha);
static_assert(kMaxAlphaF == 0.99f && kMinAlphaF == 1.0f / 255.0f && kTStopF == 1e-4f && kMinDepthAlphaF == 1e-10f,
              "the float kernels use exactly these values");
constexpr int kPrefetch = 8;

template <class V>
struct RowRange {
  int r0, r1;  // inclusive, r0 > r1 when empty
};

template <class V>
inline RowRange<V> rows_of(const Splat& s, const TileJob& job) {
  const float lo = s.my - s.ext_y - float(job.y0) - 0.5f;
  const float hi = s.my + s.ext_y - float(job.y0) - 0.5f;
  RowRange<V> r;
  r.r0 = lo <= 0.f ? 0 : int(__builtin_ceilf(lo));
  r.r1 = hi >= float(job.h - 1) ? job.h - 1 : int(__builtin_floorf(hi));
  if (hi < 0.f) r.r1 = -1;
  return r;
}

// The chunks [c0, c1) of one row that the region sigma <= tau reaches: on the row, sigma is a
// quadratic in dx whose roots bound the pixel centres (a small margin keeps it conservative).
struct ChunkRange {
  int c0, c1;
};

template <int kL>
// inv_a = 1 / s.a, hoisted out of the row loop (the margin absorbs its rounding).
inline ChunkRange row_chunks(const Splat& s, float dyf, float inv_a, const TileJob& job) {
  constexpr int kCpr = 16 / kL;
  // With one chunk per row the scalar root test costs about as much as evaluating the row,
  // and rows_of() already bounds the rows: evaluate it (the alpha mask does the rest).
  if constexpr (kCpr == 1) return {0, 1};
  const float tau = s.tau * 1.0001f + 1e-4f;
  const float disc = dyf * dyf * (s.b * s.b - s.a * s.c) + 2.f * s.a * tau;
  if (disc < 0.f) return {0, 0};
  const float half = __builtin_sqrtf(disc) * inv_a;
  const float centre = s.mx + s.b * dyf * inv_a;
  const float margin = 0.01f + 1e-4f * (half + __builtin_fabsf(centre - s.mx));
  const float lo = centre - half - margin - float(job.x0) - 0.5f;  // in tile pixel units
  const float hi = centre + half + margin - float(job.x0) - 0.5f;
  if (hi < 0.f || lo > float(job.w - 1)) return {0, 0};
  if (kCpr == 1) return {0, 1};
  int c0 = lo <= 0.f ? 0 : int(lo) / kL;
  int c1 = hi >= 15.f ? kCpr : int(hi) / kL + 1;
  return {c0, c1};
}

template <class V>
void forward_tile_impl(const TileJob& job, const TileImages& img) {
  using F = typename V::F;
  using M = typename V::M;
  constexpr int L = V::L, kCpr = 16 / L, kChunks = 256 / L;
  alignas(64) float t_buf[256], cr[256], cg[256], cb[256], dz[256], last[256];
  M active[kChunks];
  bool done[kChunks];
  int n_done = 0;
  F pxs[kCpr];
  for (int c = 0; c < kCpr; ++c) pxs[c] = V::add(V::lane_offsets(), V::set1(float(job.x0 + c * L) + 0.5f));
  for (int ci = 0; ci < kChunks; ++ci) {
    const int row = ci / kCpr, col0 = (ci % kCpr) * L;
    const int valid = row < job.h ? (job.w - col0 < 0 ? 0 : (job.w - col0 > L ? L : job.w - col0)) : 0;
    active[ci] = V::first_lanes(valid);
    done[ci] = valid == 0;
    n_done += done[ci];
    V::store(t_buf + ci * L, V::set1(1.f));
    V::store(cr + ci * L, V::zero());
    V::store(cg + ci * L, V::zero());
    V::store(cb + ci * L, V::zero());
    V::store(dz + ci * L, V::zero());
    V::store(last + ci * L, V::zero());
  }
  const F max_alpha = V::set1(kMaxAlphaF), min_alpha = V::set1(kMinAlphaF);
  const F t_stop = V::set1(kTStopF), one = V::set1(1.f), zero = V::zero();
  for (int k = 0; k < job.count && n_done < kChunks; ++k) {
    // Records are visited in depth order, i.e. scattered in memory: fetch ahead.
    if (k + kPrefetch < job.count) __builtin_prefetch(&job.splats[job.list[k + kPrefetch]]);
    const Splat& s = job.splats[job.list[k]];
    const RowRange<V> rr = rows_of<V>(s, job);
    if (rr.r0 > rr.r1) continue;
    const F mx = V::set1(s.mx), a2 = V::set1(0.5f * s.a), op = V::set1(s.opacity);
    const F colr = V::set1(s.r), colg = V::set1(s.g), colb = V::set1(s.bl), z = V::set1(s.z);
    const F kv = V::set1(float(k + 1));
    const float inv_a = 1.f / s.a;
    for (int row = rr.r0; row <= rr.r1; ++row) {
      const float dyf = s.my - (float(job.y0 + row) + 0.5f);
      const ChunkRange cr_ = row_chunks<L>(s, dyf, inv_a, job);
      if (cr_.c0 >= cr_.c1) continue;
      const F bdy = V::set1(s.b * dyf), cdy = V::set1(0.5f * s.c * dyf * dyf);
      for (int cc = cr_.c0; cc < cr_.c1; ++cc) {
        const int ci = row * kCpr + cc;
        if (done[ci]) continue;
        const F dx = V::sub(mx, pxs[cc]);
        const F sigma = V::fmadd(V::fmadd(a2, dx, bdy), dx, cdy);
        const F alpha = V::min(max_alpha, V::mul(op, V::exp_neg(sigma)));
        const M m = V::and_(active[ci], V::and_(V::ge(sigma, zero), V::ge(alpha, min_alpha)));
        if (!V::any(m)) continue;
        float* tp = t_buf + ci * L;
        const F tv = V::load(tp);
        const F tn = V::mul(tv, V::sub(one, alpha));
        const M stop = V::and_(m, V::le(tn, t_stop));
        const M add = V::andnot(m, stop);
        // Zero weight outside `add`: acc + 0 * colour leaves those lanes unchanged.
        const F w = V::maskz_mul(add, alpha, tv);
        V::store(cr + ci * L, V::fmadd(w, colr, V::load(cr + ci * L)));
        V::store(cg + ci * L, V::fmadd(w, colg, V::load(cg + ci * L)));
        V::store(cb + ci * L, V::fmadd(w, colb, V::load(cb + ci * L)));
        V::store(dz + ci * L, V::fmadd(w, z, V::load(dz + ci * L)));
        V::mask_store(tp, add, tn);
        V::mask_store(last + ci * L, add, kv);
        if (V::any(stop)) {
          active[ci] = V::andnot(active[ci], stop);
          if (!V::any(active[ci])) done[ci] = true, ++n_done;
        }
      }
    }
  }
  for (int row = 0; row < job.h; ++row)
    for (int x = 0; x < job.w; ++x) {
      const int i = row * 16 + x;
      const long pix = long(job.y0 + row) * img.width + job.x0 + x;
      const float t = t_buf[i];
      img.color[3 * pix] = cr[i] + t * job.bg[0];
      img.color[3 * pix + 1] = cg[i] + t * job.bg[1];
      img.color[3 * pix + 2] = cb[i] + t * job.bg[2];
      const float a = 1.f - t;
      img.alpha[pix] = a;
      img.depth[pix] = dz[i] / (a > kMinDepthAlphaF ? a : kMinDepthAlphaF);
      img.t_final[pix] = t;
      img.n_contrib[pix] = int32_t(last[i]);
    }
}

// Backward per pixel keeps T (un-composited by division) and q = T_final dL/dalpha_out -
// sum_{j behind} dL/dC . w_j c_j: then dL/dalpha_k = T_k (c_k . dL/dC) + q / (1 - alpha_k), so
// no per-channel suffix sums are needed. Per Gaussian, the lanes accumulate u = vis dL/dalpha
// and its moments in dx, dy; d sigma = -o u turns them into the mean and conic gradients at the
// end. kDepth is false when no depth gradient comes in (the trainer's case).
template <class V, bool kDepth>
void backward_tile_impl(const TileJob& job, const TileImages& img, const TileGradIn& gin, TileGradOut& out) {
  using F = typename V::F;
  using M = typename V::M;
  constexpr int L = V::L, kCpr = 16 / L, kChunks = 256 / L;
  alignas(64) float t_buf[256], q_buf[256], last[256];
  alignas(64) float gr[256], gg[256], gb[256], gn[kDepth ? 256 : L];
  float chunk_last[kChunks];
  int k_max = 0;
  double bg0 = 0, bg1 = 0, bg2 = 0;
  for (int row = 0; row < 16; ++row) {
    const bool in_rows = row < job.h;
    const long pix0 = long(job.y0 + row) * img.width + job.x0;
    for (int x = 0; x < 16; ++x) {
      const int i = row * 16 + x;
      if (!in_rows || x >= job.w) {
        t_buf[i] = 1.f, last[i] = 0.f, q_buf[i] = 0.f, gr[i] = gg[i] = gb[i] = 0.f;
        if (kDepth) gn[i] = 0.f;
        continue;
      }
      const long pix = pix0 + x;
      const float tf = img.t_final[pix];
      const int nc = img.n_contrib[pix];
      t_buf[i] = tf, last[i] = float(nc);
      k_max = nc > k_max ? nc : k_max;
      const float c0 = gin.d_color ? gin.d_color[3 * pix] : 0.f;
      const float c1 = gin.d_color ? gin.d_color[3 * pix + 1] : 0.f;
      const float c2 = gin.d_color ? gin.d_color[3 * pix + 2] : 0.f;
      const float ga = gin.d_alpha ? gin.d_alpha[pix] : 0.f;
      gr[i] = c0, gg[i] = c1, gb[i] = c2;
      float g_a = ga - (job.bg[0] * c0 + job.bg[1] * c1 + job.bg[2] * c2);
      if (kDepth) {
        const float gd = gin.d_depth[pix];
        const float a_out = 1.f - tf;
        gn[i] = gd / (a_out > kMinDepthAlphaF ? a_out : kMinDepthAlphaF);
        if (a_out > kMinDepthAlphaF) g_a -= gd * gin.depth[pix] / a_out;
      }
      q_buf[i] = tf * g_a;
      bg0 += double(tf) * c0, bg1 += double(tf) * c1, bg2 += double(tf) * c2;
    }
  }
  out.d_bg[0] = bg0, out.d_bg[1] = bg1, out.d_bg[2] = bg2;
  for (int ci = 0; ci < kChunks; ++ci) {
    float mxl = 0.f;
    for (int l = 0; l < L; ++l) mxl = last[ci * L + l] > mxl ? last[ci * L + l] : mxl;
    chunk_last[ci] = mxl;
  }
  F pxs[kCpr];
  for (int c = 0; c < kCpr; ++c) pxs[c] = V::add(V::lane_offsets(), V::set1(float(job.x0 + c * L) + 0.5f));
  const F max_alpha = V::set1(kMaxAlphaF), min_alpha = V::set1(kMinAlphaF);
  const F one = V::set1(1.f), zero = V::zero();
  for (int k = job.count - 1; k >= k_max; --k)
    for (int j = 0; j < kSlotFloats; ++j) out.slots[long(out.row[k]) * kSlotFloats + j] = 0.f;
  for (int k = k_max - 1; k >= 0; --k) {
    float* slot = out.slots + long(out.row[k]) * kSlotFloats;
    if (k >= kPrefetch) __builtin_prefetch(&job.splats[job.list[k - kPrefetch]]);
    const Splat& s = job.splats[job.list[k]];
    const RowRange<V> rr = rows_of<V>(s, job);
    // acc[]: u, u dx, u dx^2, u dy, u dx dy, u dy^2, w dL/dr, w dL/dg | w dL/db, w dL/dz.
    F acc[8] = {zero, zero, zero, zero, zero, zero, zero, zero};
    F acc_b = zero, acc_z = zero;
    const F mx = V::set1(s.mx), a2 = V::set1(0.5f * s.a), op = V::set1(s.opacity);
    const F colr = V::set1(s.r), colg = V::set1(s.g), colb = V::set1(s.bl), z = V::set1(s.z);
    const F kv = V::set1(float(k));
    const float kf = float(k);
    const float inv_a = 1.f / s.a;
    for (int row = rr.r0; row <= rr.r1; ++row) {
      const float dyf = s.my - (float(job.y0 + row) + 0.5f);
      const ChunkRange cr_ = row_chunks<L>(s, dyf, inv_a, job);
      if (cr_.c0 >= cr_.c1) continue;
      const F dy = V::set1(dyf), dy2 = V::set1(dyf * dyf);
      const F bdy = V::set1(s.b * dyf), cdy = V::set1(0.5f * s.c * dyf * dyf);
      for (int cc = cr_.c0; cc < cr_.c1; ++cc) {
        const int ci = row * kCpr + cc;
        if (!(kf < chunk_last[ci])) continue;
        const int o = ci * L;
        const F dx = V::sub(mx, pxs[cc]);
        const F sigma = V::fmadd(V::fmadd(a2, dx, bdy), dx, cdy);  // exactly as forward
        const F vis = V::exp_neg(sigma);
        const F ov = V::mul(op, vis);
        const F alpha = V::min(max_alpha, ov);
        const M m = V::and_(V::lt(kv, V::load(last + o)), V::and_(V::ge(sigma, zero), V::ge(alpha, min_alpha)));
        if (!V::any(m)) continue;
        const F inv = V::div(one, V::sub(one, alpha));
        const F t_old = V::load(t_buf + o);
        const F tv = V::select(m, V::mul(t_old, inv), t_old);
        V::store(t_buf + o, tv);
        const F w = V::maskz_mul(m, alpha, tv);
        const F g_r = V::load(gr + o), g_g = V::load(gg + o), g_b = V::load(gb + o);
        F cgv = V::fmadd(colb, g_b, V::fmadd(colg, g_g, V::mul(colr, g_r)));
        if (kDepth) {
          const F g_n = V::load(gn + o);
          cgv = V::fmadd(z, g_n, cgv);
          acc_z = V::fmadd(w, g_n, acc_z);
        }
        acc[6] = V::fmadd(w, g_r, acc[6]);
        acc[7] = V::fmadd(w, g_g, acc[7]);
        acc_b = V::fmadd(w, g_b, acc_b);
        const F q = V::load(q_buf + o);
        const F d_alpha = V::fmadd(tv, cgv, V::mul(inv, q));
        V::store(q_buf + o, V::fnmadd(w, cgv, q));
        const M mu = V::and_(m, V::le(ov, max_alpha));  // the clamp stops the gradient
        const F u = V::maskz_mul(mu, vis, d_alpha);
        const F ux = V::mul(u, dx);
        acc[0] = V::add(acc[0], u);
        acc[1] = V::add(acc[1], ux);
        acc[2] = V::fmadd(ux, dx, acc[2]);
        acc[3] = V::fmadd(u, dy, acc[3]);
        acc[4] = V::fmadd(ux, dy, acc[4]);
        acc[5] = V::fmadd(u, dy2, acc[5]);
      }
    }
    alignas(32) float r[8];
    V::reduce8(acc, r);
    const float nop = -s.opacity;  // d sigma = -o u
    slot[0] = nop * (s.a * r[1] + s.b * r[3]);
    slot[1] = nop * (s.b * r[1] + s.c * r[3]);
    slot[2] = 0.5f * nop * r[2];
    slot[3] = nop * r[4];
    slot[4] = 0.5f * nop * r[5];
    slot[5] = r[0];
    slot[6] = r[6], slot[7] = r[7], slot[8] = V::reduce(acc_b);
    slot[9] = kDepth ? V::reduce(acc_z) : 0.f;
  }
}

template <class V>
void backward_tile_dispatch(const TileJob& job, const TileImages& img, const TileGradIn& gin, TileGradOut& out) {
  if (gin.d_depth)
    backward_tile_impl<V, true>(job, img, gin, out);
  else
    backward_tile_impl<V, false>(job, img, gin, out);
}
