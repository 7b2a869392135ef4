#pragma once
// The one logger of core/: levelled lines to stderr (or a sink a test installs), with a quiet switch.
// Command output (JSON, tables) is the app's and goes to stdout; core only logs diagnostics here.
#include <functional>
#include <string>

namespace prism3d {

enum class LogLevel { kDebug, kInfo, kWarning, kError };

// Lines below this level are dropped (default kInfo).
void set_log_level(LogLevel level);
LogLevel log_level();
// Quiet: nothing below kError is written, whatever the level.
void set_log_quiet(bool quiet);
bool log_quiet();
// Whether a line of this level would be written now.
bool log_enabled(LogLevel level);

// Where the lines go; an empty sink restores stderr. Tests use it to see what core logged.
using LogSink = std::function<void(LogLevel, const std::string& line)>;
void set_log_sink(LogSink sink);

// Writes one line (a newline is added) when the level is enabled; thread-safe.
void log_line(LogLevel level, const std::string& line);
// printf-style.
void logf(LogLevel level, const char* format, ...) __attribute__((format(printf, 2, 3)));

}  // namespace prism3d
