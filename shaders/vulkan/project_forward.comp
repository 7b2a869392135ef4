#version 460
// Projection forward: per Gaussian, its splat record, its tile rectangle and how many tiles it
// is binned into (0 when culled). The CPU backend's binning rule: visible, and opacity >= 1/255.
#include "common.glsl"

layout(local_size_x = 256) in;

layout(push_constant, std430) uniform Push {
  Floats params;
  Floats gauss;
  Floats splats;  // [N][kSplatFloats]
  Uints rects;    // [N][4] tile rectangle x0 x1 y0 y1
  Uints counts;   // [N] tiles binned
  Floats unused5, unused6, unused7, unused8, unused9;
  uint n, width, height, sh_degree, tiles_x, tiles_y, u0, u1;
} pc;

#include "projection.glsl"

void main() {
  const uint i = global_index();
  if (i >= pc.n) return;
  const Projection pr = project(i);
  const uint so = kSplatFloats * i;
  pc.counts.v[i] = 0u;
  pc.splats.v[so + 10u] = 0.0;
  if (!pr.visible) return;
  pc.splats.v[so + 10u] = pr.radius;
  if (!(log(pr.opacity) + log(255.0) > 0.0)) return;
  const vec3 raw = sh_color_raw(i, int(pc.sh_degree));
  pc.splats.v[so + 0u] = pr.mean2d.x;
  pc.splats.v[so + 1u] = pr.mean2d.y;
  pc.splats.v[so + 2u] = pr.conic.x;
  pc.splats.v[so + 3u] = pr.conic.y;
  pc.splats.v[so + 4u] = pr.conic.z;
  pc.splats.v[so + 5u] = pr.opacity;
  pc.splats.v[so + 6u] = max(raw.x, 0.0);
  pc.splats.v[so + 7u] = max(raw.y, 0.0);
  pc.splats.v[so + 8u] = max(raw.z, 0.0);
  pc.splats.v[so + 9u] = pr.p.z;
  pc.splats.v[so + 11u] = float((raw.x > 0.0 ? 1 : 0) | (raw.y > 0.0 ? 2 : 0) | (raw.z > 0.0 ? 4 : 0));
  const uint ro = 4u * i;
  pc.rects.v[ro] = uint(pr.rect.x), pc.rects.v[ro + 1u] = uint(pr.rect.y);
  pc.rects.v[ro + 2u] = uint(pr.rect.z), pc.rects.v[ro + 3u] = uint(pr.rect.w);
  pc.counts.v[i] = uint((pr.rect.y - pr.rect.x) * (pr.rect.w - pr.rect.z));
}
