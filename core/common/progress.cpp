#include "core/common/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace prism3d {

Progress::Progress(std::string label, long total, bool quiet, std::FILE* out)
    : label_(std::move(label)),
      total_(std::max(1L, total)),
      quiet_(quiet),
      tty_(isatty(fileno(out)) != 0),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - std::chrono::hours(1)) {}

Progress::~Progress() {
  if (!finished_) finish();
}

double Progress::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::string Progress::format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%02ld:%02ld", t / 60, t % 60);
  return buf;
}

void Progress::update(long done, const std::string& extra) {
  done_ = std::clamp(done, 0L, total_);
  extra_ = extra;
  auto now = std::chrono::steady_clock::now();
  // Terminals redraw at 10 Hz; logs get a line every 10 s so CI output stays readable.
  auto period = tty_ ? std::chrono::milliseconds(100) : std::chrono::milliseconds(10000);
  if (now - last_draw_ >= period) {
    last_draw_ = now;
    draw(false);
  }
}

void Progress::finish(const std::string& extra) {
  if (finished_) return;
  finished_ = true;
  if (!extra.empty()) extra_ = extra;
  draw(true);
}

void Progress::draw(bool final_line) {
  if (quiet_) return;
  double el = elapsed_seconds();
  double frac = static_cast<double>(done_) / total_;
  double rate = el > 0 ? done_ / el : 0;
  double eta = rate > 0 ? (total_ - done_) / rate : NAN;
  if (tty_) {
    constexpr int kWidth = 28;
    int filled = static_cast<int>(frac * kWidth);
    std::string bar(filled, '#');
    bar.resize(kWidth, '-');
    std::fprintf(out_, "\r%s [%s] %ld/%ld %.1f/s elapsed %s eta %s %s\033[K", label_.c_str(), bar.c_str(), done_,
                 total_, rate, format_duration(el).c_str(), format_duration(final_line ? 0 : eta).c_str(),
                 extra_.c_str());
    if (final_line) std::fputc('\n', out_);
  } else {
    std::fprintf(out_, "%s %ld/%ld (%.0f%%) %.1f/s elapsed %s eta %s %s\n", label_.c_str(), done_, total_, frac * 100,
                 rate, format_duration(el).c_str(), format_duration(final_line ? 0 : eta).c_str(), extra_.c_str());
  }
  std::fflush(out_);
}

}  // namespace prism3d
