// Image files: 8/16-bit PNG and JPEG round trips, channel handling (grey, RGBA, grey and CMYK
// JPEGs), header-only size, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>
// jpeglib.h needs FILE and size_t declared first.
#include <jpeglib.h>

#include <opencv2/imgcodecs.hpp>

#include "core/io/image.hpp"
#include "io_test_util.hpp"

namespace prism3d::io {
namespace {
using test::ScratchDir;

Image gradient(int w, int h) {
  Image im;
  im.width = w;
  im.height = h;
  im.data.resize(size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = im.pixel(x, y);
      p[0] = float(x) / (w - 1);
      p[1] = float(y) / (h - 1);
      p[2] = 0.25f;
    }
  return im;
}

float max_abs_diff(const Image& a, const Image& b) {
  float m = 0;
  for (size_t i = 0; i < a.data.size(); ++i) m = std::max(m, std::abs(a.data[i] - b.data[i]));
  return m;
}

TEST(Image, Png8And16RoundTrip) {
  ScratchDir dir;
  const Image g = gradient(17, 9);
  write_image(dir / "a8.png", g, 8);
  write_image(dir / "a16.png", g, 16);
  const Image r8 = read_image(dir / "a8.png");
  const Image r16 = read_image(dir / "a16.png");
  ASSERT_EQ(r8.width, 17);
  ASSERT_EQ(r8.height, 9);
  EXPECT_LE(max_abs_diff(g, r8), 0.5f / 255 + 1e-6f);
  EXPECT_LE(max_abs_diff(g, r16), 0.5f / 65535 + 1e-6f);
  // RGB order: red grows with x.
  EXPECT_NEAR(r8.pixel(16, 0)[0], 1.0f, 1e-6f);
  EXPECT_NEAR(r8.pixel(16, 0)[2], 0.25f, 1.0f / 255);
  EXPECT_EQ(cv::imread((dir / "a16.png").string(), cv::IMREAD_UNCHANGED).depth(), CV_16U);
}

TEST(Image, JpegRoundTripIsClose) {
  ScratchDir dir;
  const Image g = gradient(32, 16);
  write_image(dir / "a.jpg", g);
  const Image r = read_image(dir / "a.jpg");
  EXPECT_LE(max_abs_diff(g, r), 0.05f);
  const ImageSize s = read_image_size(dir / "a.jpg");
  EXPECT_EQ(s.width, 32);
  EXPECT_EQ(s.height, 16);
}

TEST(Image, GrayAndRgbaAreConvertedToRgb) {
  ScratchDir dir;
  cv::Mat gray(4, 6, CV_8UC1, cv::Scalar(51));
  cv::imwrite((dir / "g.png").string(), gray);
  cv::Mat bgra(4, 6, CV_16UC4, cv::Scalar(0, 0, 65535, 1000));  // red, almost transparent
  cv::imwrite((dir / "r.png").string(), bgra);
  const Image g = read_image(dir / "g.png");
  EXPECT_NEAR(g.pixel(5, 3)[0], 0.2f, 1e-6f);
  EXPECT_NEAR(g.pixel(5, 3)[2], 0.2f, 1e-6f);
  const Image r = read_image(dir / "r.png");
  EXPECT_FLOAT_EQ(r.pixel(0, 0)[0], 1.0f);
  EXPECT_FLOAT_EQ(r.pixel(0, 0)[1], 0.0f);
  EXPECT_EQ(read_image_size(dir / "r.png").width, 6);
  EXPECT_EQ(read_image_size(dir / "r.png").height, 4);
}

// A CMYK JPEG (print workflows, some scanners) as libjpeg writes it: Adobe marker, inverted
// channels as Photoshop stores them. OpenCV writes only grey and BGR JPEGs, hence libjpeg here.
std::vector<unsigned char> cmyk_jpeg(int w, int h, const unsigned char cmyk_inverted[4]) {
  jpeg_compress_struct c{};
  jpeg_error_mgr err{};
  c.err = jpeg_std_error(&err);
  jpeg_create_compress(&c);
  unsigned char* out = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &out, &size);
  c.image_width = JDIMENSION(w);
  c.image_height = JDIMENSION(h);
  c.input_components = 4;
  c.in_color_space = JCS_CMYK;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, 95, TRUE);
  jpeg_start_compress(&c, TRUE);
  std::vector<unsigned char> row(size_t(w) * 4);
  for (int x = 0; x < w; ++x) std::copy(cmyk_inverted, cmyk_inverted + 4, row.data() + size_t(x) * 4);
  while (c.next_scanline < c.image_height) {
    JSAMPROW r = row.data();
    jpeg_write_scanlines(&c, &r, 1);
  }
  jpeg_finish_compress(&c);
  std::vector<unsigned char> bytes(out, out + size);
  jpeg_destroy_compress(&c);
  std::free(out);
  return bytes;
}

TEST(Image, CmykAndGreyJpegsAreReadAsRgb) {
  ScratchDir dir;
  // Pure red in inverted CMYK (C=0, M=Y=100 %, K=0 stored as 255 - value).
  const unsigned char red[4] = {255, 0, 0, 255};
  const std::vector<unsigned char> j = cmyk_jpeg(24, 16, red);
  {
    std::FILE* f = std::fopen((dir / "cmyk.jpg").c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(j.data(), 1, j.size(), f);
    std::fclose(f);
  }
  const Image r = read_image(dir / "cmyk.jpg");
  ASSERT_EQ(r.width, 24);
  ASSERT_EQ(r.height, 16);
  EXPECT_NEAR(r.pixel(5, 5)[0], 1.0f, 0.03f);
  EXPECT_NEAR(r.pixel(5, 5)[1], 0.0f, 0.03f);
  EXPECT_NEAR(r.pixel(5, 5)[2], 0.0f, 0.03f);
  EXPECT_EQ(read_image_size(dir / "cmyk.jpg").width, 24);
  EXPECT_EQ(read_image_reduced(dir / "cmyk.jpg", 2).width, 12);
  // A greyscale (one-component) JPEG: the grey in all three channels.
  cv::imwrite((dir / "grey.jpg").string(), cv::Mat(16, 24, CV_8UC1, cv::Scalar(102)));
  const Image g = read_image(dir / "grey.jpg");
  ASSERT_EQ(g.width, 24);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(g.pixel(3, 7)[c], 0.4f, 0.01f) << c;
}

TEST(Image, ValuesAreClampedOnWrite) {
  ScratchDir dir;
  Image g = gradient(4, 4);
  g.data[0] = 3.0f;
  g.data[1] = -1.0f;
  write_image(dir / "c.png", g);
  const Image r = read_image(dir / "c.png");
  EXPECT_FLOAT_EQ(r.data[0], 1.0f);
  EXPECT_FLOAT_EQ(r.data[1], 0.0f);
}

TEST(Image, ErrorsNameTheFile) {
  ScratchDir dir;
  test::expect_error([&] { read_image(dir / "missing.png"); }, {"missing.png", "not found"});
  test::write_text(dir / "bad.png", "\x89PNG garbage garbage garbage");
  test::expect_error([&] { read_image(dir / "bad.png"); }, {"bad.png", "cannot decode"});
  write_image(dir / "t.png", gradient(8, 8));
  const std::string png = test::read_text(dir / "t.png");
  test::write_text(dir / "trunc.png", png.substr(0, png.size() / 2));
  test::expect_error([&] { read_image(dir / "trunc.png"); }, {"trunc.png"});
  test::write_text(dir / "trunc.jpg", "\xFF\xD8\xFF\xE0\x00\x10JFIF");
  test::expect_error([&] { read_image_size(dir / "trunc.jpg"); }, {"trunc.jpg", "start-of-frame"});
  test::expect_error([&] { write_image(dir / "x.bmp", gradient(2, 2)); }, {"x.bmp", ".png"});
  test::expect_error([&] { write_image(dir / "x.jpg", gradient(2, 2), 16); }, {"x.jpg", "16 bits need PNG"});
  Image wrong = gradient(2, 2);
  wrong.data.pop_back();
  test::expect_error([&] { write_image(dir / "w.png", wrong); }, {"w.png", "size"});
}

}  // namespace
}  // namespace prism3d::io
