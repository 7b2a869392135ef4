#pragma once
// Helpers for the io tests: a scratch directory per test and an assertion that a call throws
// prism3d::Error whose message contains given fragments.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <string>

#include "core/common/error.hpp"

namespace prism3d::io::test {

class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "_" + info->name() : "io";
    for (char& c : name)
      if (c == '/') c = '_';
    path_ = std::filesystem::temp_directory_path() / ("prism3d_io_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& s) const { return path_ / s; }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::filesystem::path& p, const std::string& s) {
  std::filesystem::create_directories(p.parent_path());
  // Unlink first: ext4 flushes a truncated-and-rewritten file on close (auto_da_alloc), which
  // makes tests that rewrite files many times slow.
  std::error_code ec;
  std::filesystem::remove(p, ec);
  std::ofstream(p, std::ios::binary) << s;
}
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Returns the message; fails the test when nothing or something else is thrown, or when a
// fragment is missing.
inline std::string expect_error(const std::function<void()>& fn, std::initializer_list<std::string> fragments) {
  try {
    fn();
  } catch (const prism3d::Error& e) {
    const std::string msg = e.what();
    for (const auto& f : fragments)
      EXPECT_NE(msg.find(f), std::string::npos) << "message: " << msg << "\nmissing: " << f;
    return msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected prism3d::Error, got std::exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected prism3d::Error, nothing was thrown";
  return {};
}

}  // namespace prism3d::io::test
