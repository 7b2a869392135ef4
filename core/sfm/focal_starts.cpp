#include "core/sfm/focal_starts.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

#include "core/common/error.hpp"

namespace prism3d::sfm {
namespace {

bool better(const IncrementalReport& a, const IncrementalReport& b) {
  if (a.registered != b.registered) return a.registered > b.registered;
  return a.observations > b.observations;
}

}  // namespace

SfmState reconstruct_from_focal_starts(const SfmState& base, const IncrementalOptions& options,
                                       const FocalStartOptions& starts, FocalStartReport* report) {
  const double side = std::max(base.camera.width, base.camera.height);
  std::vector<double> tried;
  auto seen = [&](double f) {
    return std::any_of(tried.begin(), tried.end(), [&](double t) { return std::abs(f - t) < starts.same_focal * t; });
  };
  SfmState best;
  FocalStartReport out;
  bool have = false;
  std::exception_ptr first_error;
  auto run = [&](double f0) {
    tried.push_back(f0);
    SfmState state;
    state.camera = base.camera;
    state.camera.f = f0;
    state.poses.assign(base.poses.size(), SfmPose{});
    state.tracks = base.tracks;
    IncrementalReport rep;
    try {
      rep = reconstruct_incremental(state, options);
    } catch (const Error&) {
      if (!first_error) first_error = std::current_exception();
      return;
    }
    ++out.passes;
    const double f1 = state.camera.f;
    const bool sane = f1 >= starts.min_focal_side * side && f1 <= starts.max_focal_side * side &&
                      focal_within(f0, f1, starts.max_focal_change);
    const bool kept = sane && (!have || better(rep, out.best));
    if (options.log) {
      std::ostringstream line;
      line << "focal start " << f0 << " px: " << rep.registered << " images, " << rep.observations
           << " observations, focal " << f1 << " px" << (sane ? "" : " (ran away)") << (kept ? ", best so far" : "");
      options.log(line.str());
    }
    if (kept) {
      best = std::move(state);
      out.best = rep;
      out.start_focal = f0;
      have = true;
    }
  };
  for (double k : starts.factors)
    if (!seen(k * base.camera.f)) run(k * base.camera.f);
  // The two-view start shapes the model more than the focal it ends at: start again from where
  // bundle adjustment took the best model, until that focal has been a start.
  for (int k = 0; k < starts.max_refined_starts && starts.retry_refined && have && !seen(best.camera.f); ++k)
    run(best.camera.f);
  if (!have) {
    if (first_error) std::rethrow_exception(first_error);
    throw Error("builtin SfM: every focal length start ran away (focal outside " +
                std::to_string(starts.min_focal_side) + "-" + std::to_string(starts.max_focal_side) +
                " x the image side, or moved more than " + std::to_string(starts.max_focal_change) +
                " x from its start)");
  }
  if (report) *report = out;
  return best;
}

}  // namespace prism3d::sfm
