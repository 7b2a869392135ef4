// The builtin SfM's tracking options: given blur paths are scaled to the working resolution,
// recentred, and refused when they reach beyond the image.
#include <gtest/gtest.h>

#include <string>

#include "core/common/error.hpp"
#include "core/sfm/builtin_stages.hpp"

namespace prism3d::sfm {
namespace {

WorkingImages two_images() {
  WorkingImages w;
  w.grey = {cv::Mat::zeros(30, 40, CV_8U), cv::Mat::zeros(30, 40, CV_8U)};
  w.sx = w.sy = 2;  // full resolution is 80x60
  return w;
}

TEST(BuiltinStages, BlurPathsAreScaledToTheWorkingImagesAndRecentred) {
  InitOptions o;
  o.flow.blur_paths = {{{0, 0}, {8, 4}}, {{-2, 0}, {2, 0}}};
  const TrackingOptions t = builtin_tracking_options(o, two_images());
  ASSERT_EQ(t.blur_paths.size(), 2u);
  EXPECT_FLOAT_EQ(t.blur_paths[0][0].x, -2.0f);
  EXPECT_FLOAT_EQ(t.blur_paths[0][1].y, 1.0f);
  EXPECT_FLOAT_EQ(t.blur_paths[1][1].x, 1.0f);
}

TEST(BuiltinStages, BlurPathBeyondTheImageIsAnError) {
  InitOptions o;
  o.flow.blur_paths = {{{0, 0}, {1, 0}}, {{0, 0}, {200, 0}}};  // second: +-50 working px, image 40 px wide
  try {
    builtin_tracking_options(o, two_images());
    FAIL() << "expected prism3d::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the blur path of image 1 reaches 50"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("beyond the 40 px image"), std::string::npos) << e.what();
  }
  o.flow.blur_paths[1] = {{0, 0}, {160, 0}};  // +-40: the whole image, still allowed
  EXPECT_NO_THROW(builtin_tracking_options(o, two_images()));
}

}  // namespace
}  // namespace prism3d::sfm
