// Runs a parser in a forked child process, so that a crash inside a third-party library on a
// corrupt file becomes an Error instead of taking the program down (docs/reliability.md, fuzz_events_h5).
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace prism3d::io {

// What the child may use, so that a parser that runs away on a corrupt file (libhdf5 1.10 can
// allocate without end on a 5 kB file) ends with an error instead of filling the machine.
struct ChildLimits {
  // Most memory the child may map beyond what it inherited at the fork (RLIMIT_AS), bytes; 0: none.
  std::size_t memory_bytes = 0;
  // Most CPU time the child may use (RLIMIT_CPU), seconds; 0: none.
  int cpu_seconds = 0;
};

// False in sanitizer builds, whose shadow memory an address-space limit would break: there
// ChildLimits::memory_bytes is not applied.
bool child_memory_limit_supported();

// Calls `work` in a child process and returns the bytes it returned. An Error (or other
// exception) thrown in the child is rethrown here as an Error with the same message; a child that
// dies before it answers (a signal, a sanitizer's exit) gives Error("`what`: corrupt file: ..."),
// and one stopped by `limits` says which limit it reached. Where no child can be started (fork
// fails), `work` runs in this process, without the limits.
std::string run_in_child(const std::function<std::string()>& work, const std::string& what,
                         const ChildLimits& limits = {});

}  // namespace prism3d::io
