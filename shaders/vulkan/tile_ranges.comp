#version 460
// Tile ranges: [start, end) of each tile's run in the sorted keys (ranges zeroed beforehand).
#include "common.glsl"

layout(local_size_x = 256) in;

layout(push_constant, std430) uniform Push {
  Floats params;
  Floats gauss;
  Floats unused2;
  Uints unused3;
  Uints unused4;
  Uints ranges;  // [tiles][2]
  Uints keys_hi;
  Floats unused7, unused8, unused9;
  uint n, width, height, sh_degree, tiles_x, tiles_y, u0, u1;  // n: number of keys
} pc;

void main() {
  const uint i = global_index();
  if (i >= pc.n) return;
  const uint t = pc.keys_hi.v[i];
  if (i == 0u || pc.keys_hi.v[i - 1u] != t) pc.ranges.v[2u * t] = i;
  if (i + 1u == pc.n || pc.keys_hi.v[i + 1u] != t) pc.ranges.v[2u * t + 1u] = i + 1u;
}
