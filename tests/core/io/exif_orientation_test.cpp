// EXIF tags read from both byte orders, malformed EXIF never crashing, and the Orientation
// applied when a JPEG is decoded (compared with OpenCV's own orientation handling and with the
// quadrant a rotation must move), at full and reduced size; truncated JPEGs refused.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/io/exif.hpp"
#include "core/io/image.hpp"
#include "io_test_util.hpp"
#include "tests/core/io/exif_jpeg.hpp"

namespace prism3d::io {
namespace {
using prism3d::test::ExifTags;
using prism3d::test::jpeg_with_exif;
using test::ScratchDir;

void write_bytes(const std::filesystem::path& p, const std::vector<unsigned char>& b) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

// 64 x 32 BGR, one flat colour per quadrant (JPEG keeps flat blocks nearly exact).
cv::Mat quadrants() {
  cv::Mat m(32, 64, CV_8UC3);
  const cv::Vec3b c[4] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}, {255, 255, 255}};  // red green / blue white
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) m.at<cv::Vec3b>(y, x) = c[(y >= 16) * 2 + (x >= 32)];
  return m;
}

TEST(Exif, ReadsTheTagsInBothByteOrders) {
  for (bool be : {false, true}) {
    ExifTags t;
    t.big_endian = be;
    t.orientation = 6;
    t.focal_35mm = 26;
    t.focal_mm = {{425, 100}};
    t.focal_plane_x_res = {{4000, 7}};
    t.focal_plane_unit = 4;
    t.pixel_x_dimension = 4000;
    t.pixel_y_dimension = 3000;
    t.make = "Testcam";
    const auto j = jpeg_with_exif(quadrants(), t);
    const ExifInfo e = read_exif(j.data(), j.size());
    ASSERT_TRUE(e.found) << be;
    EXPECT_EQ(e.orientation, 6);
    EXPECT_EQ(e.focal_35mm, 26.0);
    EXPECT_DOUBLE_EQ(*e.focal_mm, 4.25);
    EXPECT_DOUBLE_EQ(*e.focal_plane_x_res, 4000.0 / 7);
    EXPECT_EQ(e.focal_plane_unit, 4);
    EXPECT_EQ(e.pixel_x_dimension, 4000);
    EXPECT_EQ(e.pixel_y_dimension, 3000);
    EXPECT_EQ(e.make, "Testcam");
  }
  EXPECT_EQ(*focal_plane_unit_mm(2), 25.4);
  EXPECT_EQ(*focal_plane_unit_mm(3), 10.0);
  EXPECT_FALSE(focal_plane_unit_mm(7));
}

TEST(Exif, MalformedOrTruncatedBytesGiveNoTagsAndNeverCrash) {
  ExifTags t;
  t.orientation = 8;
  t.focal_35mm = 28;
  t.focal_mm = {{5, 1}};
  t.focal_plane_x_res = {{1000, 1}};
  const auto j = jpeg_with_exif(quadrants(), t);
  // Every prefix: either the tags are all there or the ones read are valid; never out of range.
  for (size_t cut = 0; cut < 200 && cut < j.size(); ++cut) {
    const ExifInfo e = read_exif(j.data(), cut);
    EXPECT_GE(e.orientation, 1);
    EXPECT_LE(e.orientation, 8);
  }
  // Every single-byte corruption of the EXIF segment.
  for (size_t i = 2; i < 120; ++i)
    for (unsigned char v : {0x00, 0xFF, 0x80}) {
      auto b = j;
      b[i] = v;
      const ExifInfo e = read_exif(b.data(), b.size());
      EXPECT_GE(e.orientation, 1);
      EXPECT_LE(e.orientation, 8);
    }
  const unsigned char png[] = {0x89, 'P', 'N', 'G', 0, 0, 0, 0};
  EXPECT_FALSE(read_exif(png, sizeof png).found);
  EXPECT_FALSE(read_exif(nullptr, 0).found);
}

// read_image applies each of the 8 orientations the way OpenCV's decoder does when asked to.
TEST(ImageOrientation, MatchesOpenCVAndMovesTheQuadrants) {
  ScratchDir dir;
  const cv::Mat q = quadrants();
  for (int o = 1; o <= 8; ++o) {
    ExifTags t;
    t.orientation = o;
    t.big_endian = o % 2 == 0;
    const auto j = jpeg_with_exif(q, t);
    const auto path = dir / ("o" + std::to_string(o) + ".jpg");
    write_bytes(path, j);
    const Image img = read_image(path);
    const cv::Mat ref = cv::imdecode(j, cv::IMREAD_COLOR);  // OpenCV applies the orientation here
    ASSERT_EQ(img.width, ref.cols) << o;
    ASSERT_EQ(img.height, ref.rows) << o;
    float worst = 0;
    for (int y = 0; y < ref.rows; ++y)
      for (int x = 0; x < ref.cols; ++x)
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::abs(img.pixel(x, y)[c] - ref.at<cv::Vec3b>(y, x)[2 - c] / 255.f));
    EXPECT_LT(worst, 1e-6f) << "orientation " << o;  // the same decoder: identical bytes
    const ImageSize s = read_image_size(path);
    EXPECT_EQ(s.width, img.width) << o;
    EXPECT_EQ(s.height, img.height) << o;
    EXPECT_EQ(s.width, o >= 5 ? 32 : 64) << o;
    // Reduced decoding keeps the orientation and halves the displayed size.
    const Image half = read_image_reduced(path, 2);
    EXPECT_EQ(half.width, img.width / 2) << o;
    EXPECT_EQ(half.height, img.height / 2) << o;
  }
  // Orientation 6 (rotate 90 degrees clockwise to view): the stored bottom-left (blue) is shown
  // top-left and the stored top-left (red) top-right; 8 (counter-clockwise): stored top-right
  // (green) top-left.
  auto rgb_at = [&](int o, int x, int y) {
    const Image img = read_image(dir / ("o" + std::to_string(o) + ".jpg"));
    const float* p = img.pixel(x, y);
    return cv::Vec3i(std::lround(p[0] * 255), std::lround(p[1] * 255), std::lround(p[2] * 255));
  };
  auto near = [](cv::Vec3i a, cv::Vec3i b) { return cv::norm(a - b, cv::NORM_INF) <= 8; };
  EXPECT_TRUE(near(rgb_at(6, 2, 2), {0, 0, 255}));
  EXPECT_TRUE(near(rgb_at(6, 29, 2), {255, 0, 0}));
  EXPECT_TRUE(near(rgb_at(8, 2, 2), {0, 255, 0}));
  EXPECT_TRUE(near(rgb_at(3, 2, 2), {255, 255, 255}));
}

TEST(ImageReduced, MatchesTheFullDecodeAreaAveragedAndNamesBadFactors) {
  ScratchDir dir;
  cv::Mat m(64, 96, CV_8UC3);
  cv::randu(m, 0, 255);
  cv::GaussianBlur(m, m, cv::Size(0, 0), 3);  // smooth: DCT scaling and area averaging agree closely
  cv::imwrite((dir / "a.jpg").string(), m, {cv::IMWRITE_JPEG_QUALITY, 98});
  cv::imwrite((dir / "a.png").string(), m);
  for (const char* name : {"a.jpg", "a.png"})
    for (int f : {2, 4}) {
      const Image full = read_image(dir / name);
      const Image red = read_image_reduced(dir / name, f);
      ASSERT_EQ(red.width, 96 / f);
      ASSERT_EQ(red.height, 64 / f);
      cv::Mat src(full.height, full.width, CV_32FC3, const_cast<float*>(full.data.data())), area;
      cv::resize(src, area, cv::Size(red.width, red.height), 0, 0, cv::INTER_AREA);
      double worst = 0;
      for (int y = 0; y < red.height; ++y)
        for (int x = 0; x < red.width; ++x)
          for (int c = 0; c < 3; ++c)
            worst = std::max(worst, double(std::abs(red.pixel(x, y)[c] - area.at<cv::Vec3f>(y, x)[c])));
      EXPECT_LT(worst, 0.03) << name << " 1/" << f;
    }
  test::expect_error([&] { read_image_reduced(dir / "a.jpg", 3); }, {"a.jpg", "factor"});
  cv::imwrite((dir / "odd.png").string(), cv::Mat(33, 48, CV_8UC3, cv::Scalar(9, 9, 9)));
  test::expect_error([&] { read_image_reduced(dir / "odd.png", 2); }, {"odd.png", "33"});
}

TEST(ImageReduced, FactorKeepsTheWorkingSideAndDividesTheImage) {
  EXPECT_EQ(reduction_factor({2832, 2128}, 640), 4);  // 708 x 532
  EXPECT_EQ(reduction_factor({6000, 4000}, 640), 8);  // 750 x 500
  EXPECT_EQ(reduction_factor({4032, 3024}, 640), 4);  // 1008 x 756: 1/8 would be 504
  EXPECT_EQ(reduction_factor({1000, 750}, 640), 1);   // 750 not a multiple of 4 is fine, 500 < 640 is not
  EXPECT_EQ(reduction_factor({1282, 962}, 640), 2);   // 641
  EXPECT_EQ(reduction_factor({4001, 3000}, 640), 1);  // odd width: no exact reduction
  EXPECT_EQ(reduction_factor({480, 320}, 640), 1);
}

TEST(ImageTruncated, AJpegCutInsideItsDataIsRefusedNamingTheFile) {
  ScratchDir dir;
  cv::Mat m(64, 96, CV_8UC3);
  cv::randu(m, 0, 255);
  ExifTags t;
  t.orientation = 1;
  auto j = jpeg_with_exif(m, t);
  j.resize(j.size() * 2 / 3);
  write_bytes(dir / "cut.jpg", j);
  test::expect_error([&] { read_image(dir / "cut.jpg"); }, {"cut.jpg", "truncated JPEG"});
  test::expect_error([&] { read_image_reduced(dir / "cut.jpg", 2); }, {"cut.jpg", "truncated JPEG"});
}

}  // namespace
}  // namespace prism3d::io
