#pragma once
// SplitMix64 finaliser: a fast, well-mixed 64-bit hash, used wherever a value must be a pure
// function of a key (procedural textures, per-pixel simulator noise) so results are deterministic.
#include <cstdint>

namespace prism3d {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace prism3d
