// Blur path files: read in the images' order, recentred; malformed lines named by file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/common/error.hpp"
#include "core/sfm/blur_paths_file.hpp"

namespace prism3d::sfm {
namespace {

namespace fs = std::filesystem;

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("prism3d_blur_paths_" + name + ".txt");
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const fs::path& file, const std::vector<std::string>& names) {
  try {
    read_blur_paths(file, names);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(BlurPathsFile, ReadsInTheImagesOrderAndRecentres) {
  const fs::path f = write("ok", "# comment\nb.png 0 0 4 2\n\na.png -1 0 1 0 3 3\n");
  const auto paths = read_blur_paths(f, {"a.png", "b.png"});
  ASSERT_EQ(paths.size(), 2u);
  ASSERT_EQ(paths[0].size(), 3u);
  EXPECT_FLOAT_EQ(paths[0][0].x, -2.0f);
  EXPECT_FLOAT_EQ(paths[0][2].y, 2.0f);
  EXPECT_FLOAT_EQ(paths[1][0].x, -2.0f);
  EXPECT_FLOAT_EQ(paths[1][1].y, 1.0f);
}

TEST(BlurPathsFile, MalformedFilesAreNamedErrors) {
  EXPECT_NE(error_of(write("odd", "a.png 1 2 3\n"), {"a.png"}).find("_odd.txt:1: expected NAME followed by pairs"),
            std::string::npos);
  EXPECT_NE(error_of(write("nan", "a.png 1 nan\n"), {"a.png"}).find("_nan.txt:1: 'nan' is not a finite number"),
            std::string::npos);
  EXPECT_NE(error_of(write("word", "a.png 1 2x\n"), {"a.png"}).find("'2x' is not a finite number"), std::string::npos);
  EXPECT_NE(error_of(write("dup", "a.png 1 2\na.png 3 4\n"), {"a.png"}).find("_dup.txt:2: a second path for a.png"),
            std::string::npos);
  EXPECT_NE(error_of(write("missing", "a.png 1 2\n"), {"a.png", "b.png"}).find("no blur path for image b.png"),
            std::string::npos);
  EXPECT_NE(error_of(fs::temp_directory_path() / "prism3d_no_such_file.txt", {"a.png"}).find("cannot open"),
            std::string::npos);
}

// Found by fuzz_blur_paths: a number past float's range became inf in the path and NaN after the
// recentring; now a named error (the fuzzer's input, verbatim).
TEST(BlurPathsFile, HugeDisplacementIsAnErrorNotInfinity) {
  const std::string huge = "6" + std::string(78, '6') + "0";
  EXPECT_NE(error_of(write("huge", "# dtant\nb.png 6 " + huge + " 4 2\n\na.png 0 7\n"), {"a.png", "b.png"})
                .find("_huge.txt:2: '" + huge + "' is beyond +-1e6 px"),
            std::string::npos);
  EXPECT_NE(error_of(write("big", "a.png 0 -1000001\n"), {"a.png"}).find("'-1000001' is beyond"), std::string::npos);
  EXPECT_EQ(read_blur_paths(write("edge", "a.png 1e6 -1e6 0 0\n"), {"a.png"})[0][0].x, 5e5f);
}

}  // namespace
}  // namespace prism3d::sfm
