// AVX2 + FMA instantiation of the tile kernels (8 lanes = half a tile row); the baseline build.
#include <immintrin.h>

#include "core/render/compositing_constants.hpp"
#include "core/render/cpu/tile_job.hpp"
#include "core/render/sh_constants.hpp"

namespace prism3d::render::cpu {
namespace {

struct Avx2 {
  using F = __m256;
  using M = __m256;
  static constexpr int L = 8;
  static F set1(float x) { return _mm256_set1_ps(x); }
  static F zero() { return _mm256_setzero_ps(); }
  static F load(const float* p) { return _mm256_load_ps(p); }
  static void store(float* p, F v) { _mm256_store_ps(p, v); }
  static F add(F a, F b) { return _mm256_add_ps(a, b); }
  static F sub(F a, F b) { return _mm256_sub_ps(a, b); }
  static F mul(F a, F b) { return _mm256_mul_ps(a, b); }
  static F div(F a, F b) { return _mm256_div_ps(a, b); }
  static F fmadd(F a, F b, F c) { return _mm256_fmadd_ps(a, b, c); }
  static F min(F a, F b) { return _mm256_min_ps(a, b); }
  static F max(F a, F b) { return _mm256_max_ps(a, b); }
  static F sqrt(F a) { return _mm256_sqrt_ps(a); }
  static F ceil(F a) { return _mm256_ceil_ps(a); }
  static M or_(M a, M b) { return _mm256_or_ps(a, b); }
  static unsigned bits(M m) { return unsigned(_mm256_movemask_ps(m)); }
  static M ge(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_GE_OQ); }
  static M le(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_LE_OQ); }
  static M lt(F a, F b) { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
  static M and_(M a, M b) { return _mm256_and_ps(a, b); }
  static M andnot(M a, M b) { return _mm256_andnot_ps(b, a); }  // a & ~b
  static bool any(M m) { return _mm256_movemask_ps(m) != 0; }
  static F select(M m, F a, F b) { return _mm256_blendv_ps(b, a, m); }
  static F madd_m(F acc, M m, F x) { return _mm256_add_ps(acc, _mm256_and_ps(m, x)); }
  static F fnmadd(F a, F b, F c) { return _mm256_fnmadd_ps(a, b, c); }  // c - a b
  static F maskz_mul(M m, F a, F b) { return _mm256_and_ps(m, _mm256_mul_ps(a, b)); }
  static void mask_store(float* p, M m, F v) { _mm256_store_ps(p, _mm256_blendv_ps(_mm256_load_ps(p), v, m)); }
  // Sums of eight vectors at once (out[j] = sum of v[j]'s lanes), a horizontal-add tree.
  static void reduce8_256(const __m256* y, float* out) {
    const __m256 t0 = _mm256_hadd_ps(y[0], y[1]), t1 = _mm256_hadd_ps(y[2], y[3]);
    const __m256 t2 = _mm256_hadd_ps(y[4], y[5]), t3 = _mm256_hadd_ps(y[6], y[7]);
    const __m256 u0 = _mm256_hadd_ps(t0, t1), u1 = _mm256_hadd_ps(t2, t3);
    _mm256_store_ps(out, _mm256_add_ps(_mm256_permute2f128_ps(u0, u1, 0x20), _mm256_permute2f128_ps(u0, u1, 0x31)));
  }
  static void reduce8(const F* v, float* out) { reduce8_256(v, out); }
  static F lane_offsets() { return _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7); }
  static M first_lanes(int n) {
    return _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(n), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
  }
  static float reduce(F v) {
    __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    s = _mm_add_ps(s, _mm_movehl_ps(s, s));
    s = _mm_add_ss(s, _mm_movehdup_ps(s));
    return _mm_cvtss_f32(s);
  }
  // exp(-s) for s >= 0 (clamped at exp(-87)); relative error about 2e-7.
  static F exp_neg(F s) {
    const F x = _mm256_max_ps(_mm256_sub_ps(_mm256_setzero_ps(), s), _mm256_set1_ps(-87.f));
    const F n =
        _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(1.44269504f)), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    F f = _mm256_fnmadd_ps(n, _mm256_set1_ps(0.693359375f), x);
    f = _mm256_fnmadd_ps(n, _mm256_set1_ps(-2.12194440e-4f), f);
    F p = _mm256_set1_ps(1.f / 720.f);
    p = _mm256_fmadd_ps(p, f, _mm256_set1_ps(1.f / 120.f));
    p = _mm256_fmadd_ps(p, f, _mm256_set1_ps(1.f / 24.f));
    p = _mm256_fmadd_ps(p, f, _mm256_set1_ps(1.f / 6.f));
    p = _mm256_fmadd_ps(p, f, _mm256_set1_ps(0.5f));
    p = _mm256_fmadd_ps(p, f, _mm256_set1_ps(1.f));
    p = _mm256_fmadd_ps(p, f, _mm256_set1_ps(1.f));
    const __m256i e = _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(n), _mm256_set1_epi32(127)), 23);
    return _mm256_mul_ps(p, _mm256_castsi256_ps(e));
  }
};

#include "core/render/cpu/tile_kernels.inl"
#include "core/render/cpu/project_kernels.inl"
#include "core/render/cpu/project_backward_kernels.inl"

}  // namespace

void project_backward_block_avx2(const ProjectBackwardUniform& u, const BackwardSaved& s, ProjectBackwardLanes& b) {
  project_backward_block_impl<Avx2>(u, s, b);
}
void project_block_avx2(const ProjectIn& in, std::size_t i0, int count, ProjectLanes& out) {
  project_block_impl<Avx2>(in, i0, count, out);
}
void forward_tile_avx2(const TileJob& job, const TileImages& img) { forward_tile_impl<Avx2>(job, img); }
void backward_tile_avx2(const TileJob& job, const TileImages& img, const TileGradIn& gin, TileGradOut& out) {
  backward_tile_dispatch<Avx2>(job, img, gin, out);
}

}  // namespace prism3d::render::cpu
