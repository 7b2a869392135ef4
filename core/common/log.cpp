#include "core/common/log.hpp"

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <mutex>
#include <vector>

namespace prism3d {
namespace {

std::atomic<LogLevel> g_level{LogLevel::kInfo};
std::atomic<bool> g_quiet{false};
std::mutex g_mutex;  // guards g_sink and keeps lines whole
LogSink g_sink;

}  // namespace

void set_log_level(LogLevel level) { g_level = level; }
LogLevel log_level() { return g_level; }
void set_log_quiet(bool quiet) { g_quiet = quiet; }
bool log_quiet() { return g_quiet; }

bool log_enabled(LogLevel level) {
  if (g_quiet && level < LogLevel::kError) return false;
  return level >= g_level.load();
}

void set_log_sink(LogSink sink) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_sink = std::move(sink);
}

void log_line(LogLevel level, const std::string& line) {
  if (!log_enabled(level)) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_sink) {
    g_sink(level, line);
    return;
  }
  std::fputs(line.c_str(), stderr);
  std::fputc('\n', stderr);
}

void logf(LogLevel level, const char* format, ...) {
  if (!log_enabled(level)) return;
  std::va_list args;
  va_start(args, format);
  std::va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::vector<char> buf(n > 0 ? static_cast<size_t>(n) + 1 : 1, '\0');
  if (n > 0) std::vsnprintf(buf.data(), buf.size(), format, args);
  va_end(args);
  log_line(level, buf.data());
}

}  // namespace prism3d
