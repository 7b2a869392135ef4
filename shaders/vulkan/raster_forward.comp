#version 460
// Rasterization forward: one workgroup per 16x16 tile, one invocation per pixel. The tile's
// splats are staged through shared memory 256 at a time and composited front to back with the
// CPU backend's rule (docs/method.md#compositing): alpha = min(0.99, o e^-sigma), skipped when
// sigma < 0 or alpha < 1/255, the pixel stops before a splat that would take T to <= 1e-4.
#include "common.glsl"

layout(local_size_x = 16, local_size_y = 16) in;

layout(push_constant, std430) uniform Push {
  Floats params;
  Floats gauss;
  Floats splats;
  Uints values;    // sorted Gaussian ids
  Uints ranges;    // [tiles][2]
  Floats color;    // [H][W][3]
  Floats alpha;    // [H][W]
  Floats depth;    // [H][W]
  Floats t_final;  // [H][W]
  Uints n_contrib; // [H][W] 1 + list position of the last splat composited (0: none)
  uint n, width, height, sh_degree, tiles_x, tiles_y, u0, u1;
} pc;

float prm_bg(int ch) { return pc.params.v[P_BG + ch]; }

shared vec2 s_mean[256];
shared vec3 s_conic[256];
shared vec4 s_color_z[256];
shared float s_opacity[256];
shared uint s_done;

void main() {
  const uint lid = gl_LocalInvocationIndex;
  const uint tile = gl_WorkGroupID.y * pc.tiles_x + gl_WorkGroupID.x;
  const uint x = gl_WorkGroupID.x * kTile + gl_LocalInvocationID.x;
  const uint y = gl_WorkGroupID.y * kTile + gl_LocalInvocationID.y;
  const bool inside = x < pc.width && y < pc.height;
  const float pxc = float(x) + 0.5, pyc = float(y) + 0.5;
  const uint start = pc.ranges.v[2u * tile], end = pc.ranges.v[2u * tile + 1u];
  float T = 1.0;
  vec3 acc = vec3(0);
  float dz = 0.0;
  uint last = 0u;
  bool done = !inside;
  for (uint b0 = start; b0 < end; b0 += 256u) {
    barrier();
    if (lid == 0u) s_done = 0u;
    if (b0 + lid < end) {
      const uint so = kSplatFloats * pc.values.v[b0 + lid];
      s_mean[lid] = vec2(pc.splats.v[so], pc.splats.v[so + 1u]);
      s_conic[lid] = vec3(pc.splats.v[so + 2u], pc.splats.v[so + 3u], pc.splats.v[so + 4u]);
      s_opacity[lid] = pc.splats.v[so + 5u];
      s_color_z[lid] = vec4(pc.splats.v[so + 6u], pc.splats.v[so + 7u], pc.splats.v[so + 8u], pc.splats.v[so + 9u]);
    }
    barrier();
    const uint count = min(256u, end - b0);
    for (uint j = 0u; j < count && !done; ++j) {
      const vec3 cn = s_conic[j];
      const float dx = s_mean[j].x - pxc, dy = s_mean[j].y - pyc;
      const float sigma = fma(fma(0.5 * cn.x, dx, cn.y * dy), dx, 0.5 * cn.z * dy * dy);
      const float a = min(kMaxAlpha, s_opacity[j] * exp(-sigma));
      if (sigma < 0.0 || a < kMinAlpha) continue;
      const float tn = T * (1.0 - a);
      if (tn <= kTransmittanceStop) {
        done = true;
        break;
      }
      const float w = a * T;
      acc = fma(vec3(w), s_color_z[j].xyz, acc);
      dz = fma(w, s_color_z[j].w, dz);
      T = tn;
      last = b0 - start + j + 1u;
    }
    if (done) atomicAdd(s_done, 1u);
    barrier();
    if (s_done == 256u) break;
  }
  if (!inside) return;
  const uint pix = y * pc.width + x;
  const vec3 bg = vec3(prm_bg(0), prm_bg(1), prm_bg(2));
  pc.color.v[3u * pix] = acc.x + T * bg.x;
  pc.color.v[3u * pix + 1u] = acc.y + T * bg.y;
  pc.color.v[3u * pix + 2u] = acc.z + T * bg.z;
  const float ao = 1.0 - T;
  pc.alpha.v[pix] = ao;
  pc.depth.v[pix] = dz / max(ao, kMinDepthAlpha);
  pc.t_final.v[pix] = T;
  pc.n_contrib.v[pix] = last;
}
