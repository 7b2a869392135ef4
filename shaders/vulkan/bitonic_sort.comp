#version 460
// One compare-exchange step (k, j) of a bitonic sort of (keys_hi, keys_lo, value) triples over a
// power-of-two count; padding entries carry keys_hi = 0xffffffff and sort last. The full triple
// is the order, so the result is unique (no stability needed).
#include "common.glsl"

layout(local_size_x = 256) in;

layout(push_constant, std430) uniform Push {
  Floats params;
  Floats gauss;
  Floats unused2;
  Uints unused3;
  Uints unused4;
  Uints unused5;
  Uints keys_hi;
  Uints keys_lo;
  Uints values;
  Floats unused9;
  uint n, width, height, sh_degree, tiles_x, tiles_y, k, j;  // n: the power-of-two count
} pc;

bool greater(uint ah, uint al, uint av, uint bh, uint bl, uint bv) {
  if (ah != bh) return ah > bh;
  if (al != bl) return al > bl;
  return av > bv;
}

void main() {
  const uint i = global_index();
  if (i >= pc.n) return;
  const uint l = i ^ pc.j;
  if (l <= i) return;
  const uint ih = pc.keys_hi.v[i], il = pc.keys_lo.v[i], iv = pc.values.v[i];
  const uint lh = pc.keys_hi.v[l], ll = pc.keys_lo.v[l], lv = pc.values.v[l];
  const bool ascending = (i & pc.k) == 0u;
  if (greater(ih, il, iv, lh, ll, lv) == ascending) {
    pc.keys_hi.v[i] = lh, pc.keys_lo.v[i] = ll, pc.values.v[i] = lv;
    pc.keys_hi.v[l] = ih, pc.keys_lo.v[l] = il, pc.values.v[l] = iv;
  }
}
