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
void write_file_atomic(const std::filesystem::path& path, const std::function<void(std::ostream&)>& writer);
// For libraries that must write the file themselves (HDF5): `writer` receives the temporary path
// in the target's directory; the file is then fsync'ed and renamed over `path`.
void write_file_atomic_via(const std::filesystem::path& path,
                           const std::function<void(const std::filesystem::path& temp)>& writer);

// Removes the temporary files (".NAME.tmp.PID.N") that writers killed mid-write left under dir
// (recursively), when process PID no longer exists; a live writer's files are kept. Returns how
// many were removed. Never throws: a folder that cannot be read is left as it is.
int remove_stale_temp_files(const std::filesystem::path& dir);

}  // namespace prism3d::io
