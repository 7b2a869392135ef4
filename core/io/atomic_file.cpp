#include "core/io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "core/common/error.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

namespace {

std::atomic<unsigned> g_temp_counter{0};

[[noreturn]] void fail(const fs::path& path, const std::string& what, int err) {
  std::string msg = path.string() + ": cannot write file: " + what;
  if (err != 0) msg += std::string(" (") + std::strerror(err) + ")";
  throw Error(msg);
}

fs::path prepare_temp_path(const fs::path& path) {
  if (path.filename().empty()) fail(path, "the path names no file", 0);
  fs::path parent = path.parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    fs::create_directories(parent, ec);
    if (ec || !fs::is_directory(parent)) fail(path, "cannot create directory " + parent.string(), ec.value());
  }
  // Appended piece by piece: GCC 12 at -O2 warns (-Wrestrict, a known false positive) on
  // "." + std::string&& here.
  std::string name = ".";
  name += path.filename().string();
  name += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(g_temp_counter.fetch_add(1));
  return parent / name;
}

void fsync_path(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

void commit(const fs::path& temp, const fs::path& path) {
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    fail(path, "rename of the temporary file failed", err);
  }
  // Best effort: makes the rename itself durable.
  fs::path parent = path.parent_path();
  fsync_path(parent.empty() ? fs::path(".") : parent, true);
}

}  // namespace

void write_file_atomic(const fs::path& path, std::string_view bytes) {
  const fs::path temp = prepare_temp_path(path);
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, "cannot create temporary file " + temp.string(), errno);
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(temp.c_str());
      fail(path, "write failed after " + std::to_string(done) + " bytes", err);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    fail(path, "fsync failed", err);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    fail(path, "close failed", err);
  }
  commit(temp, path);
}

void write_file_atomic(const fs::path& path, const std::function<void(std::ostream&)>& writer) {
  std::ostringstream out(std::ios::binary);
  writer(out);
  if (!out) fail(path, "formatting the content failed", 0);
  write_file_atomic(path, out.view());
}

void write_file_atomic_via(const fs::path& path, const std::function<void(const fs::path& temp)>& writer) {
  const fs::path temp = prepare_temp_path(path);
  try {
    writer(temp);
  } catch (...) {
    std::error_code ec;
    fs::remove(temp, ec);
    throw;
  }
  std::error_code ec;
  if (!fs::is_regular_file(temp, ec)) fail(path, "the writer produced no file", 0);
  fsync_path(temp, false);
  commit(temp, path);
}

namespace {
// The PID of a name written by prepare_temp_path(), or -1 when the name is not one.
long temp_file_pid(const std::string& name) {
  if (name.size() < 2 || name[0] != '.') return -1;
  const std::size_t at = name.rfind(".tmp.");
  if (at == std::string::npos || at == 0) return -1;
  const std::string rest = name.substr(at + 5);  // PID.N
  const std::size_t dot = rest.find('.');
  if (dot == 0 || dot == std::string::npos || dot + 1 == rest.size()) return -1;
  for (std::size_t k = 0; k < rest.size(); ++k)
    if (k != dot && (rest[k] < '0' || rest[k] > '9')) return -1;
  return std::strtol(rest.substr(0, dot).c_str(), nullptr, 10);
}
}  // namespace

int remove_stale_temp_files(const fs::path& dir) {
  int removed = 0;
  std::error_code ec;
  fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    const long pid = temp_file_pid(it->path().filename().string());
    if (pid <= 0) continue;
    // kill(pid, 0) fails with ESRCH only when no such process exists (EPERM: it exists).
    if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    if (fs::remove(it->path(), rm)) ++removed;
  }
  return removed;
}

}  // namespace prism3d::io
