#version 460
// The bitonic sort's steps with j <= 256 in shared memory: each workgroup sorts its own block of
// 512 (keys_hi, keys_lo, value) triples (bitonic_sort.comp has the order and the global steps).
// k = 0: every step of k = 2 .. 512 (the sort within each block); else the steps j = 256 .. 1 of
// that k.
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
  uint n, width, height, sh_degree, tiles_x, tiles_y, k, u1;  // n: the power-of-two count (>= 512)
} pc;

shared uint s_hi[512], s_lo[512], s_val[512];

bool greater(uint a, uint b) {
  if (s_hi[a] != s_hi[b]) return s_hi[a] > s_hi[b];
  if (s_lo[a] != s_lo[b]) return s_lo[a] > s_lo[b];
  return s_val[a] > s_val[b];
}

void step(uint base, uint k, uint j) {
  const uint t = gl_LocalInvocationID.x;
  const uint i = 2u * j * (t / j) + t % j, l = i + j;
  const bool ascending = ((base + i) & k) == 0u;
  if (greater(i, l) == ascending) {
    const uint h = s_hi[i], lo = s_lo[i], v = s_val[i];
    s_hi[i] = s_hi[l], s_lo[i] = s_lo[l], s_val[i] = s_val[l];
    s_hi[l] = h, s_lo[l] = lo, s_val[l] = v;
  }
  barrier();
}

void main() {
  const uint block = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  const uint base = 512u * block;
  if (base >= pc.n) return;  // uniform: whole workgroups only
  const uint t = gl_LocalInvocationID.x;
  for (uint r = 0u; r < 2u; ++r) {
    const uint q = t + 256u * r;
    s_hi[q] = pc.keys_hi.v[base + q], s_lo[q] = pc.keys_lo.v[base + q], s_val[q] = pc.values.v[base + q];
  }
  barrier();
  if (pc.k == 0u) {
    for (uint k = 2u; k <= 512u; k <<= 1)
      for (uint j = k >> 1; j > 0u; j >>= 1) step(base, k, j);
  } else {
    for (uint j = 256u; j > 0u; j >>= 1) step(base, pc.k, j);
  }
  for (uint r = 0u; r < 2u; ++r) {
    const uint q = t + 256u * r;
    pc.keys_hi.v[base + q] = s_hi[q], pc.keys_lo.v[base + q] = s_lo[q], pc.values.v[base + q] = s_val[q];
  }
}
