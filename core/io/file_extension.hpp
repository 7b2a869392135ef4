#pragma once
// A file's extension in lower case (".png", ".mp4", ".h5"): how the readers and writers pick a
// format, whatever case the user's file name has.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace prism3d::io {

inline std::string lowercase_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

}  // namespace prism3d::io
