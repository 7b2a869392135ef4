// Regressions from the reliability work (issue 9): corrupt and truncated PNGs fail with one
// message naming the byte offset before libpng sees them; the npy shape parser (rewritten without
// std::views::split so that clang builds it); the LLFF shape message shows the shape; an events.h5
// whose t + t_offset overflows int64 is an error, not undefined behaviour; a small JPEG or PNG
// whose header claims a huge image is refused before it is decoded.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cstdint>
#include <cstring>
#include <limits>

#include "core/common/crc32.hpp"
#include "core/io/events.hpp"
#include "core/io/events_h5.hpp"
#include "core/io/image.hpp"
#include "core/io/llff.hpp"
#include "core/io/npy.hpp"
#include "io_test_util.hpp"

namespace prism3d::io {
namespace {
using test::ScratchDir;

// A fuzzer's input, kept verbatim in tests/fuzz/regressions/.
std::string regression_file(const char* name) {
  return test::read_text(std::filesystem::path(PRISM3D_TESTS_DIR) / "fuzz" / "regressions" / name);
}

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
  ScratchDir dir;
  for (const char* name : {"x.jpg", "x.png"}) {
    test::write_text(dir / name, regression_file("not_an_image_dicm.jpg"));
    test::expect_error([&] { read_image(dir / name); }, {name, "cannot decode image (corrupt or unsupported format)"});
    test::expect_error([&] { read_image_size(dir / name); }, {name});
  }
  write_image(dir / "a.jpg", test_image());  // a real JPEG still reads
  EXPECT_EQ(read_image(dir / "a.jpg").width, 7);
}

// Found by fuzz_image (three times): a 524-byte .jpg whose frame header claims 12037x14895 was decoded as a
// full-size image (libjpeg fills the missing data with grey): 180 Mpx, 2 GB of float pixels and a
// timeout for a file that holds none of them. Its Huffman data needs at least one bit per 8x8 block,
// so it is refused from the headers (the fuzzer's input verbatim, less the byte that picks the
// name). A PNG whose IDAT chunks are too small for its IHDR size is refused the same way.
TEST(ReliabilityRegression, SmallFileClaimingAHugeImageIsRefusedBeforeDecoding) {
  ScratchDir dir;
  test::write_text(dir / "big.jpg", regression_file("jpeg_huge_header.jpg"));
  EXPECT_EQ(read_image_size(dir / "big.jpg").width, 12037);  // the header alone is read as it says
  test::expect_error([&] { read_image(dir / "big.jpg"); },
                     {"big.jpg", "truncated JPEG", "12037x14895", "needs at least 350"});
  test::expect_error([&] { read_image_reduced(dir / "big.jpg", 8); }, {"big.jpg", "truncated JPEG"});
  // Found next: a TEM marker (FF 01, no length field) before the scan made the header walk skip
  // past the end, so the check was never reached; libjpeg skips it and decodes 2309x65027.
  test::write_text(dir / "tem.jpg", regression_file("jpeg_huge_header_tem_marker.jpg"));
  test::expect_error([&] { read_image(dir / "tem.jpg"); }, {"tem.jpg", "truncated JPEG", "2309x65027"});
  // And then: FF 00 between segments (no marker; libjpeg skips it) was read as a segment length.
  test::write_text(dir / "ff00.jpg", regression_file("jpeg_huge_header_ff00.jpg"));
  test::expect_error([&] { read_image(dir / "ff00.jpg"); }, {"ff00.jpg", "truncated JPEG", "14895x12032"});
  // The same for a PNG: a real one with its IHDR size raised to 30000x30000 (CRC recomputed).
  write_image(dir / "a.png", test_image());
  std::string s = test::read_text(dir / "a.png");
  const unsigned char big[8] = {0, 0, 0x75, 0x30, 0, 0, 0x75, 0x30};
  std::memcpy(s.data() + 16, big, 8);
  const std::uint32_t crc = prism3d::crc32(reinterpret_cast<const unsigned char*>(s.data()) + 12, 17);
  for (int k = 0; k < 4; ++k) s[29 + k] = static_cast<char>(crc >> (24 - 8 * k));
  test::write_text(dir / "big.png", s);
  test::expect_error([&] { read_image(dir / "big.png"); }, {"big.png", "corrupt PNG", "30000x30000", "IDAT"});
  // Real images of both kinds still read, including a flat one that compresses well.
  EXPECT_EQ(read_image(dir / "a.png").width, 7);
  Image flat;
  flat.width = 640;
  flat.height = 480;
  flat.data.assign(size_t(640) * 480 * 3, 0.5f);
  for (const char* name : {"flat.jpg", "flat.png"}) {
    write_image(dir / name, flat);
    EXPECT_EQ(read_image(dir / name).height, 480) << name;
  }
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

// Found by fuzz_events_h5: an integer dataset whose type claims 0 bytes divided by zero in the
// storage check (SIGFPE), and a chunked dataset claiming 5.7e16 elements in a 5 kB file was
// allocated for. Both are errors now, in this process (not only in read_events' child process).
TEST(ReliabilityRegression, EventsH5ZeroSizeTypeAndHugeLengthAreErrors) {
  const auto dir = std::filesystem::path(PRISM3D_TESTS_DIR) / "fuzz" / "regressions";
  test::expect_error([&] { read_events_h5_in_process(dir / "events_h5_zero_size_type.h5"); },
                     {"events_h5_zero_size_type.h5", "dataset events/t", "integer type of 0 bytes"});
  test::expect_error(
      [&] { read_events_h5_in_process(dir / "events_h5_huge_length.h5"); },
      {"events_h5_huge_length.h5", "dataset events/t", "claims 56576470318841876 elements", "stores only"});
}

}  // namespace
}  // namespace prism3d::io
