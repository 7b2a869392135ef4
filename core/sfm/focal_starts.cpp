#include "core/sfm/focal_starts.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <string>
#include <vector>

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
  // One start's reconstruction, with its progress lines held back so that starts run side by
  // side log as if they had run one after the other.
  struct Start {
    double f0 = 0;
    SfmState state;
    IncrementalReport report;
    std::exception_ptr error;  // prism3d::Error: this start gave no model
    std::exception_ptr fatal;  // anything else, rethrown outside the parallel loop
    std::vector<std::string> lines;
  };
  auto reconstruct = [&](Start& s) {
    s.state.camera = base.camera;
    s.state.camera.f = s.f0;
    s.state.poses.assign(base.poses.size(), SfmPose{});
    s.state.tracks = base.tracks;
    IncrementalOptions o = options;
    if (options.log) o.log = [&s](const std::string& line) { s.lines.push_back(line); };
    try {
      s.report = reconstruct_incremental(s.state, o);
    } catch (const Error&) {
      s.error = std::current_exception();
    } catch (...) {
      s.fatal = std::current_exception();
    }
  };
  // Starts are judged in the order they were listed, whatever order they finished in.
  auto judge = [&](Start& s) {
    if (s.fatal) std::rethrow_exception(s.fatal);
    if (options.log)
      for (const auto& line : s.lines) options.log(line);
    if (s.error) {
      if (!first_error) first_error = s.error;
      return;
    }
    ++out.passes;
    const double f1 = s.state.camera.f;
    const bool sane = f1 >= starts.min_focal_side * side && f1 <= starts.max_focal_side * side &&
                      focal_within(s.f0, f1, starts.max_focal_change);
    const bool kept = sane && (!have || better(s.report, out.best));
    if (options.log) {
      std::ostringstream line;
      line << "focal start " << s.f0 << " px: " << s.report.registered << " images, " << s.report.observations
           << " observations, focal " << f1 << " px" << (sane ? "" : " (ran away)") << (kept ? ", best so far" : "");
      options.log(line.str());
    }
    if (kept) {
      best = std::move(s.state);
      out.best = s.report;
      out.start_focal = s.f0;
      have = true;
    }
  };
  // The listed starts are independent: they run `threads` at a time (each reconstruction is
  // single-threaded, and RANSAC seeds its thread's own RNG), with the same result for any count.
  std::vector<Start> first;
  for (double k : starts.factors)
    if (!seen(k * base.camera.f)) {
      tried.push_back(k * base.camera.f);
      first.emplace_back().f0 = k * base.camera.f;
    }
  const int count = static_cast<int>(first.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, std::min(starts.threads, count)))
  for (int i = 0; i < count; ++i) reconstruct(first[i]);
  for (auto& s : first) judge(s);
  first.clear();
  // The two-view start shapes the model more than the focal it ends at: start again from where
  // bundle adjustment took the best model, until that focal has been a start.
  for (int k = 0; k < starts.max_refined_starts && starts.retry_refined && have && !seen(best.camera.f); ++k) {
    Start s;
    s.f0 = best.camera.f;
    tried.push_back(s.f0);
    reconstruct(s);
    judge(s);
  }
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
