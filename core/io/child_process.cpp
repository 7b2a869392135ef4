#include "core/io/child_process.hpp"

#include <csignal>
#include <cerrno>
#include <cstring>
#include <exception>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "core/common/error.hpp"

namespace prism3d::io {
namespace {

// The child's answer: one tag byte ('O' bytes follow, 'E' a message follows), then the payload.
bool write_all(int fd, const char* data, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    data += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

[[noreturn]] void child_main(int fd, const std::function<std::string()>& work) {
  // A crash here is expected on some corrupt files: no core file in the user's folder.
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  char tag = 'O';
  std::string payload;
  try {
    payload = work();
  } catch (const std::exception& e) {
    tag = 'E';
    payload = e.what();
  } catch (...) {
    tag = 'E';
    payload = "unknown error";
  }
  const bool ok = write_all(fd, &tag, 1) && write_all(fd, payload.data(), payload.size());
  ::close(fd);
  ::_exit(ok ? 0 : 3);  // no atexit handlers, no flush of the parent's stdio buffers
}

}  // namespace

std::string run_in_child(const std::function<std::string()>& work, const std::string& what) {
  int fds[2];
  if (::pipe(fds) != 0) return work();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return work();
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(fds[1], work);
  }
  ::close(fds[1]);
  std::string answer;
  char buf[1 << 16];
  while (true) {
    const ssize_t r = ::read(fds[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    answer.append(buf, static_cast<size_t>(r));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  // No answer means the child died in the parser: killed by a signal, or ended by a sanitizer's
  // report (exit status 1 under ASan).
  if (WIFSIGNALED(status) || answer.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFSIGNALED(status) ? std::string(::strsignal(WTERMSIG(status)))
                                                : "exit status " + std::to_string(WEXITSTATUS(status));
    throw Error(what + ": corrupt file: its reader crashed on it (" + how + ")");
  }
  if (answer[0] == 'E') throw Error(answer.substr(1));
  answer.erase(0, 1);  // in place: the answer can be the whole events file
  return answer;
}

}  // namespace prism3d::io
