// The core logger: levels, the quiet switch and the sink.
#include "core/common/log.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace prism3d {
namespace {

class LogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    set_log_sink([this](LogLevel, const std::string& line) { lines.push_back(line); });
  }
  void TearDown() override {
    set_log_sink({});
    set_log_level(LogLevel::kInfo);
    set_log_quiet(false);
  }
  std::vector<std::string> lines;
};

TEST_F(LogTest, LinesBelowTheLevelAreDropped) {
  log_line(LogLevel::kDebug, "hidden");
  log_line(LogLevel::kInfo, "shown");
  set_log_level(LogLevel::kDebug);
  log_line(LogLevel::kDebug, "now shown");
  EXPECT_EQ(lines, (std::vector<std::string>{"shown", "now shown"}));
}

TEST_F(LogTest, QuietKeepsOnlyErrors) {
  set_log_quiet(true);
  log_line(LogLevel::kWarning, "warning");
  log_line(LogLevel::kError, "error");
  EXPECT_EQ(lines, (std::vector<std::string>{"error"}));
}

TEST_F(LogTest, PrintfStyle) {
  logf(LogLevel::kInfo, "[init %6.1fs] %s %d", 1.25, "x", 3);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "[init    1.2s] x 3");
}

}  // namespace
}  // namespace prism3d
