#include "core/sfm/stage_timer.hpp"

#include <cstdio>

#include "core/common/log.hpp"

namespace prism3d::sfm {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

StageTimer::StageTimer(std::vector<std::pair<std::string, double>>& timings, bool quiet)
    : timings_(timings), quiet_(quiet), start_(Clock::now()), last_(start_) {}

void StageTimer::log(const std::string& line) const {
  if (!quiet_) logf(LogLevel::kInfo, "[init %6.1fs] %s", seconds_since(start_), line.c_str());
}

void StageTimer::stage(const std::string& name, const std::string& detail) {
  const double s = seconds_since(last_);
  timings_.emplace_back(name, s);
  last_ = Clock::now();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", s);
  log(name + ": " + detail + " (" + buf + " s)");
}

double StageTimer::total() const { return seconds_since(start_); }

}  // namespace prism3d::sfm
