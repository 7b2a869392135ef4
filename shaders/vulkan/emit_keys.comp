#version 460
// Tile binning: Gaussian i writes one (tile, depth) key per tile of its rectangle, from its
// offset in the exclusive prefix sum of the counts. Sorting the keys (bitonic_sort.comp) then
// gives each tile's list front to back, ties in Gaussian order, as the CPU backend's lists.
#include "common.glsl"

layout(local_size_x = 256) in;

layout(push_constant, std430) uniform Push {
  Floats params;
  Floats gauss;
  Floats splats;
  Uints rects;
  Uints counts;
  Uints offsets;  // [N] exclusive prefix sum of counts
  Uints keys_hi;  // tile id
  Uints keys_lo;  // depth bits (z > 0: the bit patterns sort like the values)
  Uints values;   // Gaussian id
  Floats unused9;
  uint n, width, height, sh_degree, tiles_x, tiles_y, u0, u1;
} pc;

void main() {
  const uint i = global_index();
  if (i >= pc.n || pc.counts.v[i] == 0u) return;
  uint o = pc.offsets.v[i];
  const uint depth = floatBitsToUint(pc.splats.v[kSplatFloats * i + 9u]);
  const uint x0 = pc.rects.v[4u * i], x1 = pc.rects.v[4u * i + 1u];
  const uint y0 = pc.rects.v[4u * i + 2u], y1 = pc.rects.v[4u * i + 3u];
  for (uint ty = y0; ty < y1; ++ty)
    for (uint tx = x0; tx < x1; ++tx) {
      pc.keys_hi.v[o] = ty * pc.tiles_x + tx;
      pc.keys_lo.v[o] = depth;
      pc.values.v[o] = i;
      ++o;
    }
}
