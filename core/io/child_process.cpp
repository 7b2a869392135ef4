#include "core/io/child_process.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>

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

// The child's mapped bytes now (VmSize), 0 when /proc is not there.
std::size_t mapped_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long pages = 0;
  const bool ok = std::fscanf(f, "%lu", &pages) == 1;
  std::fclose(f);
  return ok ? std::size_t(pages) * std::size_t(::sysconf(_SC_PAGESIZE)) : 0;
}

// AddressSanitizer and ThreadSanitizer reserve terabytes of shadow memory and map more of it as
// the program allocates, which an address-space limit would break.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define PRISM3D_SHADOW_MEMORY 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define PRISM3D_SHADOW_MEMORY 1
#endif
#endif
#ifdef PRISM3D_SHADOW_MEMORY
constexpr bool kAddressSpaceLimitWorks = false;
#else
constexpr bool kAddressSpaceLimitWorks = true;
#endif

}  // namespace

bool child_memory_limit_supported() { return kAddressSpaceLimitWorks; }

namespace {

void apply_limits(const ChildLimits& limits) {
  if (limits.memory_bytes > 0 && kAddressSpaceLimitWorks) {
    const std::size_t now = mapped_bytes();
    if (now > 0) {
      const rlimit as{now + limits.memory_bytes, now + limits.memory_bytes};
      ::setrlimit(RLIMIT_AS, &as);
    }
  }
  if (limits.cpu_seconds > 0) {
    // The soft limit sends SIGXCPU, the hard one a second later SIGKILL.
    const rlimit cpu{rlim_t(limits.cpu_seconds), rlim_t(limits.cpu_seconds) + 1};
    ::setrlimit(RLIMIT_CPU, &cpu);
  }
}

[[noreturn]] void child_main(int fd, const std::function<std::string()>& work, const std::string& what,
                             const ChildLimits& limits) {
  // A crash here is expected on some corrupt files: no core file in the user's folder.
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  apply_limits(limits);
  char tag = 'O';
  std::string payload;
  try {
    payload = work();
  } catch (const std::bad_alloc&) {
    tag = 'E';
    payload = what + ": corrupt file: reading it needs more than " + std::to_string(limits.memory_bytes >> 20) +
              " MiB of memory";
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

std::string run_in_child(const std::function<std::string()>& work, const std::string& what, const ChildLimits& limits) {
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
    child_main(fds[1], work, what, limits);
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
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  const double cpu_used = double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                          1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  // No answer means the child died in the parser: killed by a signal, or ended by a sanitizer's
  // report (exit status 1 under ASan).
  if (WIFSIGNALED(status) && limits.cpu_seconds > 0 && cpu_used >= limits.cpu_seconds - 0.05 &&
      (WTERMSIG(status) == SIGXCPU || WTERMSIG(status) == SIGKILL))
    throw Error(what + ": corrupt file: its reader ran past " + std::to_string(limits.cpu_seconds) + " s of CPU time");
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
