// Round trips of COLMAP models through our binary and text writers/readers, and model discovery.
#include <gtest/gtest.h>

#include "colmap_test_model.hpp"
#include "core/io/colmap_model.hpp"
#include "io_test_util.hpp"

namespace prism3d::io {
namespace {
using test::ScratchDir;

TEST(ColmapModel, BinaryRoundTripIsExact) {
  ScratchDir dir;
  const ColmapModel m = test::make_test_model();
  write_colmap_model_binary(m, dir / "bin");
  const ColmapModel r = read_colmap_model(dir / "bin");
  test::expect_models_equal(m, r, 0.0);
}

TEST(ColmapModel, TextRoundTripIsExact) {
  ScratchDir dir;
  const ColmapModel m = test::make_test_model();
  write_colmap_model_text(m, dir / "txt");
  EXPECT_TRUE(std::filesystem::exists(dir / "txt" / "cameras.txt"));
  const ColmapModel r = read_colmap_model(dir / "txt");
  test::expect_models_equal(m, r, 0.0);
}

TEST(ColmapModel, BinaryIsPreferredWhenBothExist) {
  ScratchDir dir;
  ColmapModel a = test::make_test_model(false);
  ColmapModel b = a;
  b.images.begin()->second.name = "other.png";
  write_colmap_model_text(a, dir.path());
  write_colmap_model_binary(b, dir.path());
  EXPECT_EQ(read_colmap_model(dir.path()).images.begin()->second.name, "other.png");
  EXPECT_EQ(read_colmap_model_text(dir.path()).images.begin()->second.name, a.images.begin()->second.name);
}

TEST(ColmapModel, ImageWithoutObservationsAndEmptyModel) {
  ScratchDir dir;
  ColmapModel m = test::make_test_model(false);
  m.points.clear();
  for (auto& [id, im] : m.images) {
    im.xys.clear();
    im.point3d_ids.clear();
  }
  write_colmap_model_text(m, dir / "t");
  test::expect_models_equal(m, read_colmap_model(dir / "t"));
  ColmapModel empty;
  write_colmap_model_binary(empty, dir / "e");
  const ColmapModel r = read_colmap_model(dir / "e");
  EXPECT_TRUE(r.cameras.empty() && r.images.empty() && r.points.empty());
}

TEST(ColmapModel, FindsSparse0ThenSparse) {
  ScratchDir dir;
  EXPECT_TRUE(find_colmap_model_dir(dir.path()).empty());
  const ColmapModel m = test::make_test_model(false);
  write_colmap_model_binary(m, dir / "sparse");  // VGGSfM layout
  EXPECT_EQ(find_colmap_model_dir(dir.path()), dir / "sparse");
  write_colmap_model_text(m, dir / "sparse" / "0");  // COLMAP layout wins
  EXPECT_EQ(find_colmap_model_dir(dir.path()), dir.path() / "sparse" / "0");
}

TEST(ColmapModel, MissingFilesAreNamed) {
  ScratchDir dir;
  test::expect_error([&] { read_colmap_model(dir / "nope"); }, {"nope", "expected a COLMAP model directory"});
  test::expect_error([&] { read_colmap_model(dir.path()); }, {"cameras.bin or cameras.txt"});
  write_colmap_model_binary(test::make_test_model(false), dir.path());
  std::filesystem::remove(dir / "points3D.bin");
  test::expect_error([&] { read_colmap_model(dir.path()); }, {"points3D.bin", "not found"});
}

TEST(ColmapModel, TextWriterRejectsNamesWithSpaces) {
  ScratchDir dir;
  ColmapModel m = test::make_test_model(false);
  m.images.begin()->second.name = "a b.png";
  test::expect_error([&] { write_colmap_model_text(m, dir.path()); }, {"whitespace"});
  EXPECT_FALSE(std::filesystem::exists(dir / "images.txt"));
}

}  // namespace
}  // namespace prism3d::io
