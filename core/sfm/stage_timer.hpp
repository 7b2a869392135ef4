#pragma once
// The initialiser's progress lines ("[init   1.2s] tracking: ...") and per-stage timings.
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace prism3d::sfm {

class StageTimer {
 public:
  // Appends each stage's seconds to `timings`; quiet: no lines.
  StageTimer(std::vector<std::pair<std::string, double>>& timings, bool quiet);
  void log(const std::string& line) const;
  // Ends the stage `name` (timed since the previous one) and logs it with its detail.
  void stage(const std::string& name, const std::string& detail);
  double total() const;

 private:
  using Clock = std::chrono::steady_clock;
  std::vector<std::pair<std::string, double>>& timings_;
  bool quiet_;
  Clock::time_point start_, last_;
};

}  // namespace prism3d::sfm
