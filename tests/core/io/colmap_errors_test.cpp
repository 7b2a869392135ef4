// Corrupt COLMAP models: every reader error names the file, the byte offset or line, and what
// was expected; truncations and random byte flips never crash.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>

#include "colmap_test_model.hpp"
#include "core/io/byte_reader.hpp"
#include "core/io/colmap_model.hpp"
#include "io_test_util.hpp"

namespace prism3d::io {
namespace {
namespace fs = std::filesystem;
using test::ScratchDir;

template <class T>
void patch(std::string& bytes, size_t at, T v) {
  ASSERT_LE(at + sizeof(T), bytes.size());
  std::memcpy(bytes.data() + at, &v, sizeof(T));
}

struct BinaryCase {
  const char* name;
  const char* file;
  std::function<void(std::string&)> mutate;
  std::vector<std::string> fragments;
};

// Offsets follow docs/formats.md#colmap-models for make_test_model(): camera 1 is SIMPLE_PINHOLE (3 params),
// image 10 is named "img_0.png".
const std::vector<BinaryCase>& binary_cases() {
  static const std::vector<BinaryCase> cases = {
      {"truncated_cameras",
       "cameras.bin",
       [](std::string& b) { b.resize(b.size() - 4); },
       {"cameras.bin", "truncated", "THIN_PRISM_FISHEYE parameters"}},
      {"count_beyond_file",
       "cameras.bin",
       [](std::string& b) { b.resize(20); },
       {"byte offset 0", "count of cameras = 11", "12 bytes are left"}},
      {"huge_camera_count",
       "cameras.bin",
       [](std::string& b) { patch<std::uint64_t>(b, 0, 1'000'000'000'000ull); },
       {"byte offset 0", "count of cameras"}},
      {"unknown_model_id",
       "cameras.bin",
       [](std::string& b) { patch<std::int32_t>(b, 12, 99); },
       {"byte offset 12", "unknown camera model id 99"}},
      {"negative_model_id",
       "cameras.bin",
       [](std::string& b) { patch<std::int32_t>(b, 12, -1); },
       {"unknown camera model id -1"}},
      {"nan_param",
       "cameras.bin",
       [](std::string& b) { patch<double>(b, 32, std::nan("")); },
       {"byte offset 32", "finite"}},
      {"inf_param",
       "cameras.bin",
       [](std::string& b) { patch<double>(b, 40, std::numeric_limits<double>::infinity()); },
       {"byte offset 40", "finite"}},
      {"zero_width",
       "cameras.bin",
       [](std::string& b) { patch<std::uint64_t>(b, 16, 0); },
       {"byte offset 8", "positive width"}},
      {"duplicate_camera",
       "cameras.bin",
       [](std::string& b) { patch<std::uint32_t>(b, 56, 1); },
       {"byte offset 56", "duplicate camera_id 1"}},
      {"trailing_bytes", "cameras.bin", [](std::string& b) { b += "xyz"; }, {"expected end of file", "3 more bytes"}},
      {"missing_camera",
       "images.bin",
       [](std::string& b) { patch<std::uint32_t>(b, 68, 999); },
       {"images.bin", "byte offset 8", "references camera 999"}},
      {"nan_quaternion",
       "images.bin",
       [](std::string& b) { patch<double>(b, 12, std::nan("")); },
       {"byte offset 12", "finite qvec"}},
      {"zero_quaternion",
       "images.bin",
       [](std::string& b) {
         for (int k = 0; k < 4; ++k) patch<double>(b, 12 + 8 * k, 0.0);
       },
       {"zero norm"}},
      {"huge_points2d_count",
       "images.bin",
       [](std::string& b) { patch<std::uint64_t>(b, 82, 1ull << 50); },
       {"byte offset 82", "count of points2D"}},
      {"bad_point3d_id",
       "images.bin",
       [](std::string& b) { patch<std::int64_t>(b, 106, -5); },
       {"byte offset 106", "point3D_id"}},
      {"huge_image_count",
       "images.bin",
       [](std::string& b) { patch<std::uint64_t>(b, 0, ~0ull); },
       {"count of images"}},
      {"unterminated_name",
       "images.bin",
       [](std::string& b) {
         patch<std::uint64_t>(b, 0, 1);
         b.resize(81);
       },
       {"byte offset 72", "NUL-terminated image name"}},
      {"duplicate_image",
       "images.bin",
       [](std::string& b) {
         // Second image starts after the first: 8 + 4+56+4 + 10 (name) + 8 + 5*24.
         patch<std::uint32_t>(b, 8 + 64 + 10 + 8 + 5 * 24, 10);
       },
       {"duplicate image_id 10"}},
      {"track_missing_image",
       "points3D.bin",
       [](std::string& b) { patch<std::uint32_t>(b, 59, 999); },
       {"points3D.bin", "byte offset 59", "track references image 999"}},
      {"track_index_out_of_range",
       "points3D.bin",
       [](std::string& b) { patch<std::uint32_t>(b, 63, 77); },
       {"byte offset 59", "point2D index 77", "only 5 points2D"}},
      {"huge_track_length",
       "points3D.bin",
       [](std::string& b) { patch<std::uint64_t>(b, 51, 1ull << 40); },
       {"byte offset 51", "count of track elements"}},
      {"nan_error",
       "points3D.bin",
       [](std::string& b) { patch<double>(b, 43, std::nan("")); },
       {"byte offset 43", "finite point error"}},
      {"truncated_points", "points3D.bin", [](std::string& b) { b.resize(b.size() - 3); }, {"truncated"}},
  };
  return cases;
}

class ColmapBinaryErrors : public ::testing::TestWithParam<size_t> {};

TEST_P(ColmapBinaryErrors, NamesFileOffsetAndExpectation) {
  const BinaryCase& c = binary_cases()[GetParam()];
  ScratchDir dir;
  write_colmap_model_binary(test::make_test_model(), dir.path());
  std::string bytes = test::read_text(dir / c.file);
  c.mutate(bytes);
  test::write_text(dir / c.file, bytes);
  std::vector<std::string> frags = c.fragments;
  frags.push_back(c.file);
  try {
    read_colmap_model(dir.path());
    ADD_FAILURE() << c.name << ": no error";
  } catch (const Error& e) {
    for (const auto& f : frags)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << c.name << ": " << e.what() << "\nmissing: " << f;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, ColmapBinaryErrors, ::testing::Range<size_t>(0, binary_cases().size()),
                         [](const auto& info) { return std::string(binary_cases()[info.param].name); });

const char* kCameras = "# c\n1 PINHOLE 64 48 50 50 32 24\n2 SIMPLE_RADIAL 64 48 50 32 24 0.01\n";
const char* kImages = "# i\n# two lines\n1 1 0 0 0 0 0 1 1 a.png\n10 20 5 11 21 -1\n2 1 0 0 0 0 0 2 2 b.png\n12 22 5\n";
const char* kPoints = "# p\n5 0 0 4 10 20 30 0.5 1 0 2 0\n";

struct TextCase {
  const char* name;
  const char* file;
  std::string from, to;  // replacement in the base text
  std::vector<std::string> fragments;
};

const std::vector<TextCase>& text_cases() {
  static const std::vector<TextCase> cases = {
      {"wrong_param_count",
       "cameras.txt",
       "50 50 32 24\n",
       "50 50 32\n",
       {"cameras.txt:2:", "PINHOLE expects 4 parameters, got 3"}},
      {"unknown_model",
       "cameras.txt",
       "SIMPLE_RADIAL",
       "FISHEYE_X",
       {"cameras.txt:3:", "unknown camera model 'FISHEYE_X'"}},
      {"nan_param", "cameras.txt", "0.01", "nan", {"cameras.txt:3:", "finite number", "'nan'"}},
      {"bad_width", "cameras.txt", "64 48 50 50", "-64 48 50 50", {"cameras.txt:2:", "WIDTH"}},
      {"duplicate_camera",
       "cameras.txt",
       "2 SIMPLE_RADIAL",
       "1 SIMPLE_RADIAL",
       {"cameras.txt:3:", "duplicate camera_id 1"}},
      {"missing_camera", "images.txt", "2 2 b.png", "2 7 b.png", {"images.txt:5:", "references camera 7"}},
      {"inf_translation", "images.txt", "0 0 2 2", "0 inf 2 2", {"images.txt:5:", "translation"}},
      {"odd_points_line", "images.txt", "12 22 5\n", "12 22\n", {"images.txt:6:", "triples"}},
      {"name_with_space", "images.txt", "a.png", "a b.png", {"images.txt:3:", "10 fields"}},
      {"duplicate_image", "images.txt", "2 1 0 0 0", "1 1 0 0 0", {"images.txt:5:", "duplicate image_id 1"}},
      {"track_missing_image", "points3D.txt", "0.5 1 0 2 0", "0.5 1 0 3 0", {"points3D.txt:2:", "image 3"}},
      {"track_bad_index",
       "points3D.txt",
       "0.5 1 0 2 0",
       "0.5 1 0 2 1",
       {"points3D.txt:2:", "point2D index 1", "only 1 points2D"}},
      {"bad_colour", "points3D.txt", "10 20 30", "10 300 30", {"points3D.txt:2:", "0..255"}},
      {"odd_track", "points3D.txt", "0.5 1 0 2 0", "0.5 1 0 2", {"points3D.txt:2:", "POINT3D_ID X Y Z"}},
      {"garbage_number", "points3D.txt", "0 0 4", "0 0x 4", {"points3D.txt:2:", "'0x'"}},
  };
  return cases;
}

class ColmapTextErrors : public ::testing::TestWithParam<size_t> {};

TEST_P(ColmapTextErrors, NamesFileLineAndExpectation) {
  const TextCase& c = text_cases()[GetParam()];
  ScratchDir dir;
  std::map<std::string, std::string> files = {
      {"cameras.txt", kCameras}, {"images.txt", kImages}, {"points3D.txt", kPoints}};
  std::string& t = files[c.file];
  const size_t at = t.find(c.from);
  ASSERT_NE(at, std::string::npos) << c.name;
  t.replace(at, c.from.size(), c.to);
  for (const auto& [n, s] : files) test::write_text(dir / n, s);
  try {
    read_colmap_model(dir.path());
    ADD_FAILURE() << c.name << ": no error";
  } catch (const Error& e) {
    for (const auto& f : c.fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << c.name << ": " << e.what() << "\nmissing: " << f;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, ColmapTextErrors, ::testing::Range<size_t>(0, text_cases().size()),
                         [](const auto& info) { return std::string(text_cases()[info.param].name); });

TEST(ColmapTextErrors, BaseModelIsValid) {
  ScratchDir dir;
  test::write_text(dir / "cameras.txt", kCameras);
  test::write_text(dir / "images.txt", kImages);
  test::write_text(dir / "points3D.txt", kPoints);
  const ColmapModel m = read_colmap_model(dir.path());
  EXPECT_EQ(m.cameras.size(), 2u);
  ASSERT_EQ(m.images.size(), 2u);
  EXPECT_EQ(m.images.at(1).xys.size(), 2u);
  EXPECT_EQ(m.images.at(1).point3d_ids[1], kInvalidPoint3DId);
  ASSERT_EQ(m.points.at(5).track.size(), 2u);
  EXPECT_EQ(m.points.at(5).track[1].image_id, 2u);
}

// Every truncation of every file must be rejected with a prism3d::Error; random byte flips must
// either parse or be rejected, never crash or hang.
TEST(ColmapBinaryFuzz, TruncationsAndByteFlips) {
  ScratchDir dir;
  write_colmap_model_binary(test::make_test_model(), dir.path());
  std::mt19937 rng(7);
  for (const char* f : {"cameras.bin", "images.bin", "points3D.bin"}) {
    const std::string orig = test::read_text(dir / f);
    for (size_t len = 0; len < orig.size(); len += 1 + len / 64) {
      test::write_text(dir / f, orig.substr(0, len));
      EXPECT_THROW(read_colmap_model(dir.path()), Error) << f << " truncated to " << len;
    }
    for (int it = 0; it < 300; ++it) {
      std::string b = orig;
      for (int k = 0; k < 3; ++k) b[rng() % b.size()] = static_cast<char>(rng());
      test::write_text(dir / f, b);
      try {
        read_colmap_model(dir.path());
      } catch (const Error&) {
      }
    }
    test::write_text(dir / f, orig);
  }
}

}  // namespace
}  // namespace prism3d::io
