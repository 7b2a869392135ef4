#pragma once
// Incremental reconstruction started from several focal lengths, keeping the model that
// registers the most images and, among those, explains the most observations: under heavy blur
// the estimated focal can be far off, and a start far below the truth converges to a
// depth-reversed model as low in error as the right one but with fewer consistent observations
// (docs/benchmarks.md).
#include <functional>
#include <string>
#include <vector>

#include "core/sfm/incremental.hpp"
#include "core/sfm/sfm_state.hpp"

namespace prism3d::sfm {

struct FocalStartOptions {
  std::vector<double> factors{1.0, 1.4, 2.0, 0.7};  // starts: factor x the estimated focal
  bool retry_refined = true;                        // then start from where bundle adjustment took the best model
  int max_refined_starts = 2;
  double same_focal = 0.03;  // starts closer than this (relative) count as one
  // Models whose focal length leaves [min, max] x the longest image side ran away (an almost
  // affine solution) and are not kept.
  double min_focal_side = 0.25, max_focal_side = 4.0;
  // So did models whose focal moved more than this factor from their start: the starts are 1.4x
  // apart, so a right model is reached from a start near it.
  double max_focal_change = 2.0;
  int threads = 1;  // the listed starts run this many at a time; the model is the same for any count
};

// Whether a focal length `to` stays within `factor` x (either way) of `from`: the run-away test of
// a focal start and of a refit of a finished model.
inline bool focal_within(double from, double to, double factor) { return to < factor * from && to * factor > from; }

struct FocalStartReport {
  IncrementalReport best;
  double start_focal = 0;
  int passes = 0;
};

// `base` holds the camera (its focal is the estimate), the image count and the tracks. Throws
// the first pass's error when no start gives a model.
SfmState reconstruct_from_focal_starts(const SfmState& base, const IncrementalOptions& options,
                                       const FocalStartOptions& starts, FocalStartReport* report);

}  // namespace prism3d::sfm
