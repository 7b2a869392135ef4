// Real-photo blur scenes: the kernel follows its Bézier path (centre at mid-exposure, centroid at
// the path's mean), the convolution is in linear light and keeps the light, and a folder of JPEGs
// becomes a scene whose blurred photos keep their EXIF and whose gt/sharp are the originals.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/common/error.hpp"
#include "core/io/byte_reader.hpp"
#include "core/io/colour.hpp"
#include "core/io/exif.hpp"
#include "core/io/image.hpp"
#include "core/synth/photo_blur.hpp"
#include "tests/core/io/exif_jpeg.hpp"

namespace prism3d::synth {
namespace {
namespace fs = std::filesystem;

TEST(PhotoBlur, KernelFollowsItsPath) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    const double L = 6 + 8 * trial;
    const KernelPath p = random_kernel_path(rng, L, 0.4);
    EXPECT_LT(cv::norm(p.at(0.5)), 1e-12);
    EXPECT_NEAR(cv::norm(p.at(1.0) - p.at(0.0)), L, 1e-9);
    const cv::Mat k = rasterize_kernel(p);
    ASSERT_EQ(k.rows % 2, 1);
    EXPECT_NEAR(cv::sum(k)[0], 1.0, 1e-5);
    // The first moment of the kernel is the path's mean, (p0 + p1 + p2) / 3 for a quadratic Bézier.
    const int R = k.rows / 2;
    cv::Point2d m(0, 0);
    for (int y = 0; y < k.rows; ++y)
      for (int x = 0; x < k.cols; ++x) m += double(k.at<float>(y, x)) * cv::Point2d(x - R, y - R);
    const cv::Point2d want = (p.p0 + p.p1 + p.p2) / 3.0;
    EXPECT_LT(cv::norm(m - want), 0.02) << "length " << L;
  }
}

io::Image flat(int w, int h, float v) {
  io::Image img;
  img.width = w;
  img.height = h;
  img.data.assign(size_t(w) * h * 3, v);
  return img;
}

TEST(PhotoBlur, ConvolvesInLinearLight) {
  // A black | white edge blurred horizontally: where half the kernel sees white, the linear value
  // is 1/2, so the sRGB value is linear_to_srgb(0.5) = 0.735, not 0.5.
  io::Image edge = flat(64, 8, 0.0f);
  for (int y = 0; y < 8; ++y)
    for (int x = 32; x < 64; ++x)
      for (int c = 0; c < 3; ++c) edge.data[(size_t(y) * 64 + x) * 3 + c] = 1.0f;
  KernelPath straight{{-10, 0}, {0, 0}, {10, 0}};
  const io::Image b = blur_in_linear_light(edge, rasterize_kernel(straight));
  const float at_edge = 0.5f * (b.data[(size_t(4) * 64 + 31) * 3] + b.data[(size_t(4) * 64 + 32) * 3]);
  EXPECT_NEAR(at_edge, io::linear_to_srgb(0.5f), 0.03f);
  // Far from the edge nothing changes, and the light is kept: the mean linear value is the same.
  EXPECT_NEAR(b.data[(size_t(4) * 64 + 2) * 3], 0.0f, 1e-6f);
  EXPECT_NEAR(b.data[(size_t(4) * 64 + 61) * 3], 1.0f, 1e-5f);
  auto mean_linear = [](const io::Image& im) {
    double s = 0;
    for (float v : im.data) s += io::srgb_to_linear(v);
    return s / double(im.data.size());
  };
  EXPECT_NEAR(mean_linear(b), mean_linear(edge), 2e-3);
  // A zero-length path is the identity.
  const io::Image same = blur_in_linear_light(edge, rasterize_kernel(KernelPath{}));
  for (size_t i = 0; i < edge.data.size(); ++i) ASSERT_NEAR(same.data[i], edge.data[i], 1e-5f);
}

TEST(PhotoBlur, FolderBecomesASceneWithEXIFAndSharpOriginals) {
  const fs::path dir = fs::temp_directory_path() / ("prism3d_photoblur_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "photos");
  cv::Mat bgr(96, 128, CV_8UC3);
  cv::randu(bgr, 0, 255);
  prism3d::test::ExifTags tags;
  tags.focal_35mm = 28;
  tags.make = "TestCam";
  for (const char* name : {"a.jpg", "b.jpg"}) {
    const auto bytes = prism3d::test::jpeg_with_exif(bgr, tags);
    std::ofstream(dir / "photos" / name, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
  PhotoBlurOptions o;
  o.length_px = 12;
  o.quiet = true;
  const PhotoBlurResult r = blur_photo_folder(dir / "photos", dir / "scene", o);
  EXPECT_EQ(r.photos, 2);
  for (const char* name : {"a.jpg", "b.jpg"}) {
    const std::string blurred = io::read_file_bytes(dir / "scene" / "images" / name);
    const io::ExifInfo exif = io::read_exif(reinterpret_cast<const unsigned char*>(blurred.data()), blurred.size());
    EXPECT_TRUE(exif.found) << name;
    ASSERT_TRUE(exif.focal_35mm.has_value()) << name;
    EXPECT_DOUBLE_EQ(*exif.focal_35mm, 28.0);
    EXPECT_EQ(exif.make, "TestCam");
    EXPECT_EQ(io::read_file_bytes(dir / "scene" / "gt" / "sharp" / name), io::read_file_bytes(dir / "photos" / name));
    // Blurred: random noise loses most of its contrast.
    const io::Image sharp = io::read_image(dir / "photos" / name),
                    blur = io::read_image(dir / "scene" / "images" / name);
    ASSERT_EQ(blur.width, sharp.width);
    auto spread = [](const io::Image& im) {
      double s = 0, s2 = 0;
      for (float v : im.data) s += v, s2 += double(v) * v;
      const double m = s / im.data.size();
      return std::sqrt(s2 / im.data.size() - m * m);
    };
    EXPECT_LT(spread(blur), 0.5 * spread(sharp)) << name;
  }
  std::ifstream kernels(dir / "scene" / "gt" / "blur_kernels.txt");
  int lines = 0;
  for (std::string l; std::getline(kernels, l);) lines += !l.empty() && l[0] != '#';
  EXPECT_EQ(lines, 2);
  // The same seed draws the same paths; a photo that is not one is named.
  EXPECT_EQ(blur_photo_folder(dir / "photos", dir / "scene2", o).lines, r.lines);
  std::ofstream(dir / "photos" / "c.jpg") << "not a jpeg";
  try {
    blur_photo_folder(dir / "photos", dir / "scene3", o);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("c.jpg"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace prism3d::synth
