#version 460
// Rasterization backward: one workgroup per tile, one invocation per pixel, the tile's list
// walked back to front from its last contributor, T un-composited by division, the CPU
// backend's per-pixel rule (core/render/cpu/tile_kernels.inl: q = T_final dL/dalpha_out -
// sum_{behind} w c . dL/dC, dL/dalpha_k = T_k c_k . dL/dC + q / (1 - alpha_k)). Each splat's
// screen gradient (the CPU slot layout) is summed over a subgroup and added with float atomics.
#extension GL_EXT_shader_atomic_float : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_vote : require
#include "common.glsl"

layout(local_size_x = 16, local_size_y = 16) in;

layout(push_constant, std430) uniform Push {
  Floats params;
  Floats gauss;
  Floats splats;
  Uints values;
  Uints ranges;
  Floats t_final;
  Uints n_contrib;
  Floats grad_in;       // [d_color 3HW | d_alpha HW | d_depth HW], parts present per `flags`
  Floats depth;         // forward depth
  Floats screen_grads;  // [N][kScreenGradFloats], zeroed beforehand
  uint n, width, height, sh_degree, tiles_x, tiles_y, flags, u1;  // flags: 1 colour, 2 alpha, 4 depth
} pc;

shared vec2 s_mean[256];
shared vec3 s_conic[256];
shared vec4 s_color_z[256];
shared float s_opacity[256];
shared uint s_id[256];
shared uint s_max_last;

void main() {
  const uint lid = gl_LocalInvocationIndex;
  const uint tile = gl_WorkGroupID.y * pc.tiles_x + gl_WorkGroupID.x;
  const uint x = gl_WorkGroupID.x * kTile + gl_LocalInvocationID.x;
  const uint y = gl_WorkGroupID.y * kTile + gl_LocalInvocationID.y;
  const bool inside = x < pc.width && y < pc.height;
  const uint np = pc.width * pc.height;
  const uint pix = inside ? y * pc.width + x : 0u;
  const float pxc = float(x) + 0.5, pyc = float(y) + 0.5;
  const bool has_color = (pc.flags & 1u) != 0u, has_alpha = (pc.flags & 2u) != 0u;
  const bool has_depth = (pc.flags & 4u) != 0u;

  float T = 1.0, q = 0.0, gn = 0.0;
  uint last = 0u;
  vec3 g = vec3(0);
  if (inside) {
    const float tf = pc.t_final.v[pix];
    T = tf;
    last = pc.n_contrib.v[pix];
    if (has_color) g = vec3(pc.grad_in.v[3u * pix], pc.grad_in.v[3u * pix + 1u], pc.grad_in.v[3u * pix + 2u]);
    const vec3 bg = vec3(pc.params.v[P_BG], pc.params.v[P_BG + 1], pc.params.v[P_BG + 2]);
    float g_a = (has_alpha ? pc.grad_in.v[3u * np + pix] : 0.0) - dot(bg, g);
    if (has_depth) {
      const float gd = pc.grad_in.v[4u * np + pix];
      const float a_out = 1.0 - tf;
      gn = gd / max(a_out, kMinDepthAlpha);
      if (a_out > kMinDepthAlpha) g_a -= gd * pc.depth.v[pix] / a_out;
    }
    q = tf * g_a;
  }
  if (lid == 0u) s_max_last = 0u;
  barrier();
  atomicMax(s_max_last, last);
  barrier();
  const int start = int(pc.ranges.v[2u * tile]);
  const int end = min(int(pc.ranges.v[2u * tile + 1u]), start + int(s_max_last));
  for (int b_end = end; b_end > start; b_end -= 256) {
    const int b0 = max(start, b_end - 256);
    barrier();
    if (b0 + int(lid) < b_end) {
      const uint id = pc.values.v[b0 + int(lid)];
      const uint so = kSplatFloats * id;
      s_id[lid] = id;
      s_mean[lid] = vec2(pc.splats.v[so], pc.splats.v[so + 1u]);
      s_conic[lid] = vec3(pc.splats.v[so + 2u], pc.splats.v[so + 3u], pc.splats.v[so + 4u]);
      s_opacity[lid] = pc.splats.v[so + 5u];
      s_color_z[lid] = vec4(pc.splats.v[so + 6u], pc.splats.v[so + 7u], pc.splats.v[so + 8u], pc.splats.v[so + 9u]);
    }
    barrier();
    for (int j = b_end - b0 - 1; j >= 0; --j) {
      const uint k = uint(b0 - start + j);
      float c[10] = float[10](0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
      bool any_c = false;
      if (k < last) {
        const vec3 cn = s_conic[j];
        const float o = s_opacity[j];
        const float dx = s_mean[j].x - pxc, dy = s_mean[j].y - pyc;
        const float sigma = fma(fma(0.5 * cn.x, dx, cn.y * dy), dx, 0.5 * cn.z * dy * dy);  // exactly as forward
        const float vis = exp(-sigma);
        const float ov = o * vis;
        const float a = min(kMaxAlpha, ov);
        if (sigma >= 0.0 && a >= kMinAlpha) {
          const float inv = 1.0 / (1.0 - a);
          T *= inv;
          const float w = a * T;
          const vec4 cz = s_color_z[j];
          float cgv = fma(cz.z, g.z, fma(cz.y, g.y, cz.x * g.x));
          if (has_depth) cgv = fma(cz.w, gn, cgv);
          const float d_alpha = fma(T, cgv, inv * q);
          q = q - w * cgv;
          const float u = ov <= kMaxAlpha ? vis * d_alpha : 0.0;
          c[0] = -o * (cn.x * u * dx + cn.y * u * dy);
          c[1] = -o * (cn.y * u * dx + cn.z * u * dy);
          c[2] = -0.5 * o * u * dx * dx;
          c[3] = -o * u * dx * dy;
          c[4] = -0.5 * o * u * dy * dy;
          c[5] = u;
          c[6] = w * g.x, c[7] = w * g.y, c[8] = w * g.z;
          c[9] = has_depth ? w * gn : 0.0;
          any_c = true;
        }
      }
      if (subgroupAny(any_c)) {
        const uint base = kScreenGradFloats * s_id[j];
        const float v0 = subgroupAdd(c[0]), v1 = subgroupAdd(c[1]), v2 = subgroupAdd(c[2]), v3 = subgroupAdd(c[3]);
        const float v4 = subgroupAdd(c[4]), v5 = subgroupAdd(c[5]), v6 = subgroupAdd(c[6]), v7 = subgroupAdd(c[7]);
        const float v8 = subgroupAdd(c[8]), v9 = subgroupAdd(c[9]);
        if (subgroupElect()) {
          atomicAdd(pc.screen_grads.v[base], v0);
          atomicAdd(pc.screen_grads.v[base + 1u], v1);
          atomicAdd(pc.screen_grads.v[base + 2u], v2);
          atomicAdd(pc.screen_grads.v[base + 3u], v3);
          atomicAdd(pc.screen_grads.v[base + 4u], v4);
          atomicAdd(pc.screen_grads.v[base + 5u], v5);
          atomicAdd(pc.screen_grads.v[base + 6u], v6);
          atomicAdd(pc.screen_grads.v[base + 7u], v7);
          atomicAdd(pc.screen_grads.v[base + 8u], v8);
          if (has_depth) atomicAdd(pc.screen_grads.v[base + 9u], v9);
        }
      }
    }
  }
}
