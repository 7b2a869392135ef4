// Runs a parser in a forked child process, so that a crash inside a third-party library on a
// corrupt file becomes an Error instead of taking the program down (docs/reliability.md, fuzz_events_h5).
#pragma once

#include <functional>
#include <string>

namespace prism3d::io {

// Calls `work` in a child process and returns the bytes it returned. An Error (or other
// exception) thrown in the child is rethrown here as an Error with the same message; a child that
// dies before it answers (a signal, a sanitizer's exit) gives Error("`what`: corrupt file: ..."). Where no child can be
// started (fork fails), `work` runs in this process.
std::string run_in_child(const std::function<std::string()>& work, const std::string& what);

}  // namespace prism3d::io
