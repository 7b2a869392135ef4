#pragma once
// Shared by the libFuzzer targets: the readers take paths, so each input is written to a scratch
// file (in $PRISM3D_FUZZ_SCRATCH, else /dev/shm when present; one folder per process) and read back. Only
// prism3d::Error is an accepted outcome; any other exception escapes and libFuzzer reports it as a crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace prism3d::fuzz {

inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    const char* env = std::getenv("PRISM3D_FUZZ_SCRATCH");  // scripts/fuzz.sh sets and removes it
    std::filesystem::path base = env && *env ? std::filesystem::path(env)
                                 : std::filesystem::is_directory("/dev/shm", ec)
                                     ? std::filesystem::path("/dev/shm")
                                     : std::filesystem::temp_directory_path();
    auto d = base / ("prism3d_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::filesystem::path write_scratch(const std::string& name, std::string_view bytes) {
  const auto p = scratch_dir() / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return p;
}

// Several files packed into one input, separated by kSplit (seeds are built the same way).
inline constexpr std::string_view kSplit = "\n@@P3DSPLIT@@\n";

inline std::vector<std::string_view> split_parts(std::string_view all, size_t n) {
  std::vector<std::string_view> parts;
  while (parts.size() + 1 < n) {
    const size_t at = all.find(kSplit);
    if (at == std::string_view::npos) break;
    parts.push_back(all.substr(0, at));
    all.remove_prefix(at + kSplit.size());
  }
  parts.push_back(all);
  parts.resize(n);
  return parts;
}

inline std::string_view as_view(const std::uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace prism3d::fuzz
