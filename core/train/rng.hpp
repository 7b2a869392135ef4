#pragma once
// The trainer's random source: a seeded std::mt19937_64 with uniform, normal and weighted
// sampling written out here (not <random> distributions, whose output differs between standard
// libraries), so that a seed gives the same run on every platform.
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace prism3d::train {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) : engine_(seed) {}

  std::uint64_t next_u64() { return engine_(); }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller; the second value of each pair is kept for the next call).
  double normal();
  // out.size() values, exactly those of as many normal() calls in a row; the uniforms are drawn
  // in order and the Box-Muller pairs evaluated on all threads (the noise of every Gaussian).
  void normals(std::span<double> out);

  // `count` indices drawn with replacement, P(i) proportional to weights[i] (weights >= 0, not
  // all zero). Inverse-CDF on double prefix sums, so the draw is exact and deterministic.
  std::vector<std::size_t> sample_weighted(std::span<const float> weights, std::size_t count);

  std::mt19937_64& engine() { return engine_; }
  // The complete state (engine and the pending Box-Muller value) as text, for checkpoints.
  std::string save_state() const;
  // Restores save_state(); returns false when the text is not a valid state.
  bool load_state(const std::string& text);

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
  std::vector<double> uniforms_;  // normals()' scratch (not part of the state)
};

}  // namespace prism3d::train
