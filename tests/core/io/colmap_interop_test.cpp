// Interoperability with the real COLMAP 3.8 (Debian's /usr/bin/colmap): models we write pass
// `colmap model_analyzer`, and models COLMAP converts read back identically.
#include <gtest/gtest.h>

#include <cstdlib>

#include "colmap_test_model.hpp"
#include "core/io/colmap_model.hpp"
#include "io_test_util.hpp"

namespace prism3d::io {
namespace {
namespace fs = std::filesystem;
using test::ScratchDir;

const char* kColmap = "/usr/bin/colmap";

int run_colmap(const std::string& args, const fs::path& log) {
  const std::string cmd =
      std::string("QT_QPA_PLATFORM=offscreen ") + kColmap + " " + args + " > '" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class ColmapInterop : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kColmap)) GTEST_SKIP() << "COLMAP not installed at " << kColmap << ": interop test skipped";
  }
};

TEST_F(ColmapInterop, ModelAnalyzerAcceptsOurBinaryAndText) {
  ScratchDir dir;
  const ColmapModel m = test::make_test_model();
  write_colmap_model_binary(m, dir / "bin");
  write_colmap_model_text(m, dir / "txt");
  for (const char* sub : {"bin", "txt"}) {
    const fs::path log = dir / (std::string(sub) + ".log");
    EXPECT_EQ(run_colmap("model_analyzer --path " + (dir / sub).string(), log), 0) << test::read_text(log);
    const std::string out = test::read_text(log);
    EXPECT_NE(out.find("Cameras: 11"), std::string::npos) << out;
    EXPECT_NE(out.find("Images: 4"), std::string::npos) << out;
    EXPECT_NE(out.find("Points: 3"), std::string::npos) << out;
  }
}

TEST_F(ColmapInterop, ModelsConvertedByColmapReadBackIdentically) {
  ScratchDir dir;
  const ColmapModel m = test::make_test_model();
  write_colmap_model_binary(m, dir / "ours_bin");
  write_colmap_model_text(m, dir / "ours_txt");
  fs::create_directories(dir / "colmap_txt");
  fs::create_directories(dir / "colmap_bin");
  const fs::path log = dir / "convert.log";
  ASSERT_EQ(run_colmap("model_converter --input_path " + (dir / "ours_bin").string() + " --output_path " +
                           (dir / "colmap_txt").string() + " --output_type TXT",
                       log),
            0)
      << test::read_text(log);
  ASSERT_EQ(run_colmap("model_converter --input_path " + (dir / "ours_txt").string() + " --output_path " +
                           (dir / "colmap_bin").string() + " --output_type BIN",
                       log),
            0)
      << test::read_text(log);
  // Binary is bit-exact. COLMAP 3.8 writes text with 17 significant digits (measured: the text
  // round trip is exact here too),
  // but allow a relative 1e-15 in case a build formats with one digit less.
  test::expect_models_equal(m, read_colmap_model_binary(dir / "colmap_bin"), 0.0);
  test::expect_models_equal(m, read_colmap_model_text(dir / "colmap_txt"), 1e-15);
}

}  // namespace
}  // namespace prism3d::io
