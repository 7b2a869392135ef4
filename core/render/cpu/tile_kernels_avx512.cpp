// AVX-512 instantiation of the tile kernels (16 lanes = one tile row). Compiled for AVX-512
// through a target pragma that covers only this file's own code (the headers above it are
// plain), and called only when the CPU reports avx512f/dq at run time.
#include <immintrin.h>

#include "core/render/compositing_constants.hpp"
#include "core/render/cpu/tile_job.hpp"
#include "core/render/sh_constants.hpp"

#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // GCC 12 false positives in avx512fintrin.h
#pragma GCC diagnostic ignored "-Wuninitialized"
// The kernels' local lambdas return vectors; they are inlined and never cross an ABI boundary.
#pragma GCC diagnostic ignored "-Wpsabi"
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx512vl,avx512bw,fma,avx2")

namespace prism3d::render::cpu {
namespace {

struct Avx512 {
  using F = __m512;
  using M = __mmask16;
  static constexpr int L = 16;
  static F set1(float x) { return _mm512_set1_ps(x); }
  static F zero() { return _mm512_setzero_ps(); }
  static F load(const float* p) { return _mm512_load_ps(p); }
  static void store(float* p, F v) { _mm512_store_ps(p, v); }
  static F add(F a, F b) { return _mm512_add_ps(a, b); }
  static F sub(F a, F b) { return _mm512_sub_ps(a, b); }
  static F mul(F a, F b) { return _mm512_mul_ps(a, b); }
  static F div(F a, F b) { return _mm512_div_ps(a, b); }
  static F fmadd(F a, F b, F c) { return _mm512_fmadd_ps(a, b, c); }
  static F min(F a, F b) { return _mm512_min_ps(a, b); }
  static F max(F a, F b) { return _mm512_max_ps(a, b); }
  static F sqrt(F a) { return _mm512_sqrt_ps(a); }
  static F ceil(F a) { return _mm512_roundscale_ps(a, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC); }
  static M or_(M a, M b) { return M(a | b); }
  static unsigned bits(M m) { return unsigned(m); }
  static M ge(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_GE_OQ); }
  static M le(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_LE_OQ); }
  static M lt(F a, F b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OQ); }
  static M and_(M a, M b) { return M(a & b); }
  static M andnot(M a, M b) { return M(a & ~b); }
  static bool any(M m) { return m != 0; }
  static F select(M m, F a, F b) { return _mm512_mask_blend_ps(m, b, a); }
  static F madd_m(F acc, M m, F x) { return _mm512_mask_add_ps(acc, m, acc, x); }
  static F fnmadd(F a, F b, F c) { return _mm512_fnmadd_ps(a, b, c); }  // c - a b
  static F maskz_mul(M m, F a, F b) { return _mm512_maskz_mul_ps(m, a, b); }
  static void mask_store(float* p, M m, F v) { _mm512_mask_store_ps(p, m, v); }
  // Sums of eight vectors at once (out[j] = sum of v[j]'s lanes), a horizontal-add tree.
  static void reduce8_256(const __m256* y, float* out) {
    const __m256 t0 = _mm256_hadd_ps(y[0], y[1]), t1 = _mm256_hadd_ps(y[2], y[3]);
    const __m256 t2 = _mm256_hadd_ps(y[4], y[5]), t3 = _mm256_hadd_ps(y[6], y[7]);
    const __m256 u0 = _mm256_hadd_ps(t0, t1), u1 = _mm256_hadd_ps(t2, t3);
    _mm256_store_ps(out, _mm256_add_ps(_mm256_permute2f128_ps(u0, u1, 0x20), _mm256_permute2f128_ps(u0, u1, 0x31)));
  }
  static void reduce8(const F* v, float* out) {
    __m256 y[8];
    for (int j = 0; j < 8; ++j) y[j] = _mm256_add_ps(_mm512_castps512_ps256(v[j]), _mm512_extractf32x8_ps(v[j], 1));
    reduce8_256(y, out);
  }
  static F lane_offsets() { return _mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15); }
  static M first_lanes(int n) { return n >= 16 ? M(0xffff) : M((1u << n) - 1u); }
  static float reduce(F v) { return _mm512_reduce_add_ps(v); }
  static F exp_neg(F s) {
    const F x = _mm512_max_ps(_mm512_sub_ps(_mm512_setzero_ps(), s), _mm512_set1_ps(-87.f));
    const F n = _mm512_roundscale_ps(_mm512_mul_ps(x, _mm512_set1_ps(1.44269504f)),
                                     _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    F f = _mm512_fnmadd_ps(n, _mm512_set1_ps(0.693359375f), x);
    f = _mm512_fnmadd_ps(n, _mm512_set1_ps(-2.12194440e-4f), f);
    F p = _mm512_set1_ps(1.f / 720.f);
    p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(1.f / 120.f));
    p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(1.f / 24.f));
    p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(1.f / 6.f));
    p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(0.5f));
    p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(1.f));
    p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(1.f));
    return _mm512_scalef_ps(p, n);
  }
};

#include "core/render/cpu/tile_kernels.inl"
#include "core/render/cpu/project_kernels.inl"
#include "core/render/cpu/project_backward_kernels.inl"

}  // namespace

void project_backward_block_avx512(const ProjectBackwardUniform& u, const BackwardSaved& s, ProjectBackwardLanes& b) {
  project_backward_block_impl<Avx512>(u, s, b);
}
void project_block_avx512(const ProjectIn& in, std::size_t i0, int count, ProjectLanes& out) {
  project_block_impl<Avx512>(in, i0, count, out);
}
void forward_tile_avx512(const TileJob& job, const TileImages& img) { forward_tile_impl<Avx512>(job, img); }
void backward_tile_avx512(const TileJob& job, const TileImages& img, const TileGradIn& gin, TileGradOut& out) {
  backward_tile_dispatch<Avx512>(job, img, gin, out);
}

}  // namespace prism3d::render::cpu

#pragma GCC pop_options
