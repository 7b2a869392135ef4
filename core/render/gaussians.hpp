#pragma once
// The Gaussian scene: structure of arrays, raw (pre-activation) parameters as they are optimised.
// Layouts (N = size()):
//   means          [N][3]      world coordinates
//   quats          [N][4]      (w, x, y, z), unnormalised; normalised on use
//   log_scales     [N][3]      s = exp(log_scale)
//   opacity_logits [N]         o = sigmoid(logit)
//   sh0            [N][3]      SH DC coefficient per channel (rgb = C0 * sh0 + 0.5 at degree 0)
//   sh_rest        [N][15][3]  SH coefficients k = 1..15 (degree 1..3), channel fastest
//   ids            [N] or []   stable identity of each Gaussian (see below)
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace prism3d::render {

inline constexpr int kShRestCoeffs = 15;  // degree 3: (3+1)^2 - 1

struct Gaussians {
  std::vector<float> means;
  std::vector<float> quats;
  std::vector<float> log_scales;
  std::vector<float> opacity_logits;
  std::vector<float> sh0;
  std::vector<float> sh_rest;
  // Identity for edits while training moves rows (relocation, densification, pruning): an edit
  // names ids, never row indices. Empty when not tracked (a PLY, a render's input); the trainer
  // and the studio give every row one (assign_gaussian_ids). The row operations of
  // gaussian_rows.hpp carry them: a moved or restored row keeps its id, a row made by copying
  // another (clone, split, MCMC relocation or growth) is a new Gaussian with a new id from
  // next_id. Ids are never reused, so an old selection can only name Gaussians that still exist.
  std::vector<std::uint64_t> ids;
  std::uint64_t next_id = 0;  // above every id handed out so far

  std::size_t size() const { return opacity_logits.size(); }
  bool has_ids() const { return !ids.empty() && ids.size() == size(); }
  // Resizes the parameter arrays only (ids are the row operations' business).
  void resize(std::size_t n) {
    means.resize(n * 3);
    quats.resize(n * 4);
    log_scales.resize(n * 3);
    opacity_logits.resize(n);
    sh0.resize(n * 3);
    sh_rest.resize(n * kShRestCoeffs * 3);
  }
  void set_zero() {
    for (auto* v : {&means, &quats, &log_scales, &opacity_logits, &sh0, &sh_rest})
      std::fill(v->begin(), v->end(), 0.0f);
  }
};

// Gradients have exactly the layout of the parameters they belong to.
using GaussianGrads = Gaussians;

}  // namespace prism3d::render
