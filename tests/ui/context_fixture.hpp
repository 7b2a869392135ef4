#pragma once
// Runs a test once per offscreen backend (EGL, OSMesa) in the same binary; skips a backend
// that cannot make a context on this machine rather than failing on it.
#include <gtest/gtest.h>

#include <memory>

#include "app/context/gl_context.hpp"
#include "core/common/error.hpp"

namespace prism3d::ui::test {

class BackendTest : public ::testing::TestWithParam<app::Backend> {
 protected:
  void SetUp() override {
    try {
      context_ = app::create_offscreen_context(GetParam());
    } catch (const Error& e) {
      GTEST_SKIP() << "no " << app::to_string(GetParam()) << " context: " << e.what();
    }
    context_->make_current();
  }
  std::unique_ptr<app::OffscreenContext> context_;
};

inline std::string backend_name(const ::testing::TestParamInfo<app::Backend>& info) {
  return app::to_string(info.param);
}

}  // namespace prism3d::ui::test
