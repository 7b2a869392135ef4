#pragma once
// Crash-safe writes: data goes to a temporary file in the same directory, is flushed and
// fsync'ed, then renamed over the target, so a killed process never leaves a torn file and the
// previous version survives a failed write (disk full, read-only directory).
#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace prism3d::io {

// Throws prism3d::Error naming the path on any failure; the target is then left untouched.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);
void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(std::ostream&)>& writer);

}  // namespace prism3d::io
