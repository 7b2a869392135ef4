#pragma once
// `prism3d synth`: renders bursts of sharp sub-frames along shaken camera paths, averages them in
// linear light into blur levels, simulates events, and writes one scene folder (docs/formats.md#scene-folder) per
// level (OUT/<name>_L<level>/) with ground truth (sharp frames, poses, sub-frame poses, points).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/events/simulator.hpp"

namespace prism3d::synth {

struct SynthOptions {
  std::filesystem::path out;
  std::string preset = "all";  // room | object | forward | all (ignored when mesh is set)
  std::filesystem::path mesh;  // user mesh (OBJ/PLY/glTF) instead of a preset
  int views = 20;
  int subframes = 11;                          // F, odd: the central one is the mid-exposure (GT) frame
  std::vector<int> levels{1, 3, 5, 7, 9, 11};  // odd, <= F
  int test_views = 5;
  int width = 400, height = 300;
  int supersample = 2;
  int texture_size = 512;  // procedural texture resolution (tests use less)
  std::uint64_t seed = 0;
  // The defaults make the benchmark at least as hard as the paper's (COLMAP holds to level 5,
  // degrades at 7, fails at 9 and 11; docs/benchmarks.md#measurements-behind-the-codes-choices).
  double shake_trans = 0.1;    // scene units (metres) over the burst, scaled per preset
  double shake_rot_deg = 5.0;  // degrees over the burst
  double exposure_s = 0.1;     // time between the first and last sub-frame of a burst
  double gap_s = 0.1;          // dead time between bursts
  int points = 4000;           // GT surface points in gt/sparse/points3D.txt
  bool events = false;
  // events.txt is ~2x the size of events.h5 (hundreds of MB at default settings): opt-in.
  bool events_txt = false;
  // The sensor; noise-free apart from the thresholds' mismatch and per-event noise unless asked.
  // Each burst starts at a random reference phase, as a camera that had been running would.
  events::EsimConfig esim{.sigma_mismatch = 0.03, .sigma_noise = 0.02, .random_reset_phase = true};
  // Adaptive sampling: render in between until the `adaptive_quantile` of |ΔL| over pixels is
  // at most adaptive_max_change·C (quantile 1 = the maximum), at most 2^depth intervals.
  double adaptive_max_change = 2.0;
  double adaptive_quantile = 0.99;
  int adaptive_max_depth = 3;
  std::function<void(const std::string&)> progress;  // one line per view
};

struct SceneReport {
  std::string name;                            // preset or mesh name
  std::vector<std::filesystem::path> folders;  // one per level
  double seconds = 0;
  std::uint64_t bytes = 0;  // on disk (hard-linked duplicates counted once)
  std::size_t events = 0;
  int renders = 0;  // including adaptive in-between frames
};

// Validates the options (throws prism3d::Error naming the option) and generates every scene.
std::vector<SceneReport> generate(const SynthOptions& options);

}  // namespace prism3d::synth
