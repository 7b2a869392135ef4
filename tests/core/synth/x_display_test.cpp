// The X connection of the VTK renderer: a display that never answers is an Error naming it after
// the retries (not VTK's abort), and every test of this binary reports how often its own
// connections had to be retried (the count is printed even when they all passed).
#include "core/synth/x_display.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/common/error.hpp"
#include "core/common/log.hpp"

namespace {

using namespace prism3d;

// Counts the retry warnings of core/synth/x_display.cpp (and still writes every line to stderr).
class XRetryCounter : public ::testing::Environment {
 public:
  void SetUp() override { install(); }
  void install() {
    set_log_sink([this](LogLevel, const std::string& line) {
      if (line.find("X connection retry") != std::string::npos) ++retries_;
      std::fprintf(stderr, "%s\n", line.c_str());
    });
  }
  void TearDown() override {
    set_log_sink({});
    std::printf("[ x11    ] X connection retries in this process: %d\n", retries_.load());
  }
  int retries() const { return retries_; }

 private:
  std::atomic<int> retries_{0};
};

XRetryCounter* const counter = static_cast<XRetryCounter*>(::testing::AddGlobalTestEnvironment(new XRetryCounter));

TEST(XDisplay, UnreachableDisplayIsAnErrorNamingItAfterTheRetries) {
  const char* old = std::getenv("DISPLAY");
  const std::string saved = old ? old : "";
  ::setenv("DISPLAY", ":9871", 1);  // no server there (no socket /tmp/.X11-unix/X9871)
  // Counted here, not by the environment: these retries are the test's, not the X server's.
  int retries = 0;
  set_log_sink(
      [&](LogLevel, const std::string& line) { retries += line.find("X connection retry") != std::string::npos; });
  std::string message;
  try {
    synth::XDisplay d;
  } catch (const Error& e) {
    message = e.what();
  }
  counter->install();
  if (old)
    ::setenv("DISPLAY", saved.c_str(), 1);
  else
    ::unsetenv("DISPLAY");
  EXPECT_NE(message.find(":9871"), std::string::npos) << message;
  EXPECT_EQ(retries, synth::XDisplay::kAttempts - 1);
}

TEST(XDisplay, UnsetDisplayIsAnErrorWithTheXvfbHint) {
  const char* old = std::getenv("DISPLAY");
  const std::string saved = old ? old : "";
  ::unsetenv("DISPLAY");
  std::string message;
  try {
    synth::XDisplay d;
  } catch (const Error& e) {
    message = e.what();
  }
  if (old) ::setenv("DISPLAY", saved.c_str(), 1);
  EXPECT_NE(message.find("xvfb-run"), std::string::npos) << message;
}

}  // namespace
