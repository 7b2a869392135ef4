#pragma once
// Progress reporting for long work: a bar with rate and ETA on a terminal, plain periodic lines
// when stderr is not a terminal (CI logs), nothing with quiet.
#include <chrono>
#include <cstdio>
#include <string>

namespace prism3d {

class Progress {
 public:
  Progress(std::string label, long total, bool quiet = false, std::FILE* out = stderr);
  ~Progress();
  // Sets the absolute position; `extra` is shown after the numbers (e.g. "loss 0.031").
  void update(long done, const std::string& extra = "");
  void finish(const std::string& extra = "");
  double elapsed_seconds() const;
  static std::string format_duration(double seconds);

 private:
  void draw(bool final_line);
  std::string label_;
  long total_;
  long done_ = 0;
  bool quiet_;
  bool tty_;
  bool finished_ = false;
  std::FILE* out_;
  std::string extra_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace prism3d
