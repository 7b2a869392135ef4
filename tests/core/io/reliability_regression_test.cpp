// Regressions from the reliability work (issue 9): corrupt and truncated PNGs fail with one
// message naming the byte offset before libpng sees them; the npy shape parser (rewritten without
// std::views::split so that clang builds it); the LLFF shape message shows the shape; an events.h5
// whose t + t_offset overflows int64 is an error, not undefined behaviour.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cstring>
#include <limits>

#include "core/io/events.hpp"
#include "core/io/image.hpp"
#include "core/io/llff.hpp"
#include "core/io/npy.hpp"
#include "io_test_util.hpp"

namespace prism3d::io {
namespace {
using test::ScratchDir;

Image test_image() {
  Image im;
  im.width = 7;
  im.height = 5;
  for (int i = 0; i < 7 * 5 * 3; ++i) im.data.push_back(float(i % 11) / 11.0f);
  return im;
}

TEST(ReliabilityRegression, PngWithACorruptChunkNamesTheOffsetAndTheChunk) {
  ScratchDir dir;
  write_image(dir / "a.png", test_image());
  std::string s = test::read_text(dir / "a.png");
  // The first chunk after the signature is IHDR (offset 8); the next one starts at 33.
  const size_t idat = s.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  s[idat + 6] ^= 0x5A;  // inside the compressed data: only the CRC notices
  test::write_text(dir / "b.png", s);
  test::expect_error([&] { read_image(dir / "b.png"); },
                     {"b.png", "byte offset " + std::to_string(idat - 4), "corrupt PNG", "'IDAT'", "CRC"});
}

TEST(ReliabilityRegression, TruncatedPngIsReportedAsTruncated) {
  ScratchDir dir;
  write_image(dir / "a.png", test_image());
  const std::string s = test::read_text(dir / "a.png");
  for (size_t keep : {size_t{8}, size_t{20}, size_t{40}, s.size() - 12, s.size() - 1}) {
    SCOPED_TRACE(keep);
    test::write_text(dir / "t.png", s.substr(0, keep));
    test::expect_error([&] { read_image(dir / "t.png"); }, {"t.png", "truncated PNG"});
  }
  // The intact file still reads, 8 and 16 bits.
  EXPECT_EQ(read_image(dir / "a.png").width, 7);
  write_image(dir / "c.png", test_image(), 16);
  EXPECT_EQ(read_image(dir / "c.png").height, 5);
}

TEST(ReliabilityRegression, PngGarbageAfterTheSignatureNeverReachesLibpng) {
  ScratchDir dir;
  write_image(dir / "a.png", test_image());
  std::string s = test::read_text(dir / "a.png");
  for (size_t i = 40; i < s.size(); ++i) s[i] = static_cast<char>(i * 37);
  test::write_text(dir / "g.png", s);
  test::expect_error([&] { read_image(dir / "g.png"); }, {"g.png", "byte offset 33"});
}

// Found by fuzz_image: a .jpg that is not a JPEG but has "DICM" at byte 128 went through OpenCV's
// format sniffing to GDCM, which asserted and aborted the process. Only PNG and JPEG reach OpenCV
// now (the fuzzer's input verbatim, as .jpg and as .png).
TEST(ReliabilityRegression, NotAPngOrJpegNeverReachesOpenCvsOtherDecoders) {
  static const unsigned char kInput[] = {
      0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x0a, 0x02, 0x01, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x02,
      0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x0a, 0x7d, 0xec, 0x97, 0xfd, 0x0a,
      0x0a, 0xff, 0xc0, 0x00, 0x11, 0x08, 0x00, 0x01, 0x00, 0x05, 0x03, 0x01, 0x22, 0x00, 0x02, 0x11, 0x01, 0x03,
      0x11, 0x01, 0xff, 0xc4, 0x00, 0x1f, 0x00, 0x00, 0x01, 0x05, 0x01, 0x01, 0x01, 0x01, 0x01, 0x01, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08, 0x09, 0x0a, 0x0b, 0xff,
      0xc4, 0x00, 0xb5, 0x10, 0x00, 0x02, 0x01, 0x03, 0x03, 0x02, 0x04, 0x03, 0x05, 0x05, 0x04, 0x04, 0x00, 0x00,
      0x01, 0x7d, 0x01, 0x02, 0x03, 0x00, 0x04, 0x11, 0x05, 0x12, 0x21, 0x30, 0x41, 0x06, 0x13, 0x51, 0x61, 0x07,
      0x22, 0x71, 0x44, 0x49, 0x43, 0x4d, 0xa1, 0x08, 0x23, 0xb9, 0x53, 0x56, 0x0d, 0xd1};
  ScratchDir dir;
  for (const char* name : {"x.jpg", "x.png"}) {
    test::write_text(dir / name, std::string(reinterpret_cast<const char*>(kInput), sizeof kInput));
    test::expect_error([&] { read_image(dir / name); }, {name, "cannot decode image (corrupt or unsupported format)"});
    test::expect_error([&] { read_image_size(dir / name); }, {name});
  }
  write_image(dir / "a.jpg", test_image());  // a real JPEG still reads
  EXPECT_EQ(read_image(dir / "a.jpg").width, 7);
}

TEST(ReliabilityRegression, NpyShapeTuples) {
  ScratchDir dir;
  write_npy(dir / "a.npy", {3}, {1, 2, 3});
  EXPECT_EQ(read_npy(dir / "a.npy").shape, (std::vector<size_t>{3}));
  write_npy(dir / "b.npy", {2, 3}, {1, 2, 3, 4, 5, 6});
  EXPECT_EQ(read_npy(dir / "b.npy").shape, (std::vector<size_t>{2, 3}));
  write_npy(dir / "c.npy", {}, {4});
  const NpyArray c = read_npy(dir / "c.npy");
  EXPECT_TRUE(c.shape.empty());
  ASSERT_EQ(c.data.size(), 1u);
  EXPECT_EQ(c.data[0], 4);
  write_npy(dir / "d.npy", {2, 0, 3}, {});
  EXPECT_EQ(read_npy(dir / "d.npy").shape, (std::vector<size_t>{2, 0, 3}));
  // A bad dimension inside the tuple is still an error.
  std::string s = test::read_text(dir / "b.npy");
  const size_t at = s.find("(2, 3)");
  ASSERT_NE(at, std::string::npos);
  s.replace(at, 6, "(2, x)");
  test::write_text(dir / "e.npy", s);
  test::expect_error([&] { read_npy(dir / "e.npy"); }, {"e.npy", "bad shape"});
}

TEST(ReliabilityRegression, LlffWrongShapeMessageShowsTheShape) {
  ScratchDir dir;
  write_npy(dir / "poses_bounds.npy", {3, 5}, std::vector<double>(15, 1.0));
  test::expect_error(
      [&] {
        read_llff_poses(dir.path(), {"a.png", "b.png", "c.png"}, 8, 6);
      },
      {"poses_bounds.npy", "got (3, 5)"});
}

TEST(ReliabilityRegression, EventsH5TimeOffsetOverflowIsAnError) {
  ScratchDir dir;
  EventStream ev;
  ev.t = {1.0, 2.0};
  ev.x = {1, 2};
  ev.y = {1, 2};
  ev.p = {1, -1};
  write_events_h5(dir / "e.h5", ev);
  {
    const hid_t f = H5Fopen((dir / "e.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t ds = H5Dcreate2(f, "t_offset", H5T_NATIVE_INT64, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const std::int64_t big = std::numeric_limits<std::int64_t>::max() - 10;
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &big), 0);
    H5Dclose(ds);
    H5Sclose(space);
    H5Fclose(f);
  }
  test::expect_error([&] { read_events(dir / "e.h5"); }, {"e.h5", "event 0", "overflows"});
}

}  // namespace
}  // namespace prism3d::io
