// Import of user models (intrinsics rescaled to the image size), EXIF focal, method parsing,
// the COLMAP runner's missing-binary message and, when /usr/bin/colmap exists, a small COLMAP run.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/common/error.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"
#include "core/sfm/colmap_runner.hpp"
#include "core/sfm/exif.hpp"
#include "core/sfm/import_model.hpp"
#include "core/sfm/initialize.hpp"
#include "synthetic_room.hpp"

namespace prism3d::sfm {
namespace {
namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(ImportModel, RescaleSameAspectAndVggsfmPaddedSquare) {
  math::CameraIntrinsics c;
  c.model = math::CameraModel::kPinhole;
  c.width = 100;
  c.height = 50;
  c.params = {80, 82, 50, 25};
  const auto r = rescale_camera(c, 400, 200);
  EXPECT_EQ(r.width, 400u);
  EXPECT_EQ(r.height, 200u);
  EXPECT_DOUBLE_EQ(r.params[0], 320);
  EXPECT_DOUBLE_EQ(r.params[1], 328);
  EXPECT_DOUBLE_EQ(r.params[2], 200);
  EXPECT_DOUBLE_EQ(r.params[3], 100);
  // VGGSfM: 1024x1024 padded square of a 1200x800 image; principal point at the square's centre.
  math::CameraIntrinsics v;
  v.model = math::CameraModel::kSimplePinhole;
  v.width = v.height = 1024;
  v.params = {900, 512, 512};
  const auto s = rescale_camera(v, 1200, 800);
  EXPECT_NEAR(s.params[0], 900 * 1200.0 / 1024, 1e-9);
  EXPECT_NEAR(s.params[1], 600, 1e-9);
  EXPECT_NEAR(s.params[2], 400, 1e-9);
  // Same size: unchanged.
  const auto same = rescale_camera(c, 100, 50);
  EXPECT_EQ(same.params, c.params);
}

TEST(ImportModel, FitsModelAndPointsToImagesAndInitializeImports) {
  const fs::path scene = fresh_dir("prism3d_sfm_import");
  io::Image img;
  img.width = 64;
  img.height = 48;
  img.data.assign(64 * 48 * 3, 0.5f);
  io::write_image(scene / "images" / "a.png", img);
  io::write_image(scene / "images" / "b.png", img);
  io::ColmapModel m;
  math::CameraIntrinsics c;
  c.camera_id = 1;
  c.model = math::CameraModel::kSimpleRadial;
  c.width = 32;
  c.height = 24;
  c.params = {30, 16, 12, 0.01};
  m.cameras[1] = c;
  for (int i = 0; i < 2; ++i) {
    io::ColmapImage im;
    im.image_id = i + 1;
    im.camera_id = 1;
    im.name = i == 0 ? "a.png" : "b.png";
    im.tvec = Eigen::Vector3d(i, 0, 0);
    im.xys = {Eigen::Vector2d(10, 6)};
    im.point3d_ids = {1};
    m.images[im.image_id] = im;
  }
  io::ColmapPoint3D p;
  p.point3d_id = 1;
  p.xyz = Eigen::Vector3d(0, 0, 5);
  p.track = {{1, 0}, {2, 0}};
  m.points[1] = p;
  io::write_colmap_model_binary(m, scene / "sparse" / "0");

  InitOptions o;
  o.method = InitMethod::kImport;
  o.quiet = true;
  const InitResult r = initialize(scene, o);
  EXPECT_EQ(r.stats.registered_images, 2);
  const auto& cam = r.model.cameras.at(1);
  EXPECT_EQ(cam.width, 64u);
  EXPECT_EQ(cam.height, 48u);
  EXPECT_DOUBLE_EQ(cam.params[0], 60);
  EXPECT_DOUBLE_EQ(cam.params[1], 32);
  EXPECT_DOUBLE_EQ(cam.params[2], 24);
  EXPECT_DOUBLE_EQ(cam.params[3], 0.01);  // distortion is resolution-free
  EXPECT_DOUBLE_EQ(r.model.images.at(1).xys[0].x(), 20);
  EXPECT_DOUBLE_EQ(r.model.images.at(1).xys[0].y(), 12);

  // A model whose images are not in the scene is refused with the folder named.
  m.images.at(1).name = "x.png";
  m.images.at(2).name = "y.png";
  io::write_colmap_model_binary(m, scene / "other");
  o.import.model = scene / "other";
  try {
    initialize(scene, o);
    FAIL() << "expected prism3d::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("images"), std::string::npos);
  }
  o.import.model = scene / "missing";
  EXPECT_THROW(initialize(scene, o), Error);
  fs::remove_all(scene);
}

// JPEG bytes: SOI, APP1 "Exif" with a little-endian TIFF: IFD0 -> ExifIFD -> 0xA405 = 28 mm.
std::vector<unsigned char> jpeg_with_focal35(unsigned mm) {
  std::vector<unsigned char> tiff = {'I',  'I',  42, 0, 8, 0, 0, 0, 1,
                                     0,  // IFD0: 1 entry
                                     0x69, 0x87, 4,  0, 1, 0, 0, 0, 26,
                                     0,    0,    0,            // ExifIFD at 26
                                     0,    0,    0,  0, 1, 0,  // Exif IFD: 1 entry
                                     0x05, 0xA4, 3,  0, 1, 0, 0, 0, static_cast<unsigned char>(mm),
                                     0,    0,    0,  0, 0, 0, 0};
  std::vector<unsigned char> app = {'E', 'x', 'i', 'f', 0, 0};
  app.insert(app.end(), tiff.begin(), tiff.end());
  const size_t len = app.size() + 2;
  std::vector<unsigned char> out = {
      0xFF, 0xD8, 0xFF, 0xE1, static_cast<unsigned char>(len >> 8), static_cast<unsigned char>(len & 0xFF)};
  out.insert(out.end(), app.begin(), app.end());
  out.insert(out.end(), {0xFF, 0xDA, 0, 2});
  return out;
}

TEST(Exif, FocalIn35mmToPixelsAndMalformedInput) {
  const auto j = jpeg_with_focal35(28);
  const auto f = focal_prior(io::read_exif(j.data(), j.size()), 1200, 800);
  ASSERT_TRUE(f.has_value());
  EXPECT_NEAR(f->px, 28 / 36.0 * 1200, 1e-9);  // 3:2 like the film: the diagonal rule is the width rule
  for (size_t cut = 0; cut + 4 < j.size(); ++cut) EXPECT_FALSE(focal_prior(io::read_exif(j.data(), cut), 1200, 800));
  const unsigned char png[] = {0x89, 'P', 'N', 'G'};
  EXPECT_FALSE(io::read_exif(png, 4).found);
}

TEST(InitMethod, ParseAndColmapMissingBinary) {
  EXPECT_EQ(parse_init_method("builtin"), InitMethod::kBuiltin);
  EXPECT_EQ(parse_init_method("colmap"), InitMethod::kColmap);
  EXPECT_EQ(parse_init_method("import"), InitMethod::kImport);
  EXPECT_THROW(parse_init_method("vggsfm"), Error);
  ColmapRunOptions o;
  o.binary = "/nonexistent/colmap";
  EXPECT_FALSE(colmap_available(o.binary));
  try {
    run_colmap(fs::temp_directory_path(), o);
    FAIL() << "expected prism3d::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("not installed"), std::string::npos);
  }
}

TEST(ColmapRunner, SmallSyntheticSequenceWhenColmapIsInstalled) {
  if (!colmap_available("/usr/bin/colmap")) GTEST_SKIP() << "/usr/bin/colmap not installed";
  const fs::path scene = fresh_dir("prism3d_sfm_colmap");
  test::SyntheticRoom room;
  const auto views = test::sweep_views(5);
  for (int k = 0; k < 5; ++k)
    io::write_image(scene / "images" / ("v" + std::to_string(k) + ".png"), room.render({views[k]}, 320, 240, 340, 2));
  InitOptions o;
  o.method = InitMethod::kColmap;
  o.quiet = true;
  const InitResult r = initialize(scene, o);
  EXPECT_GE(r.stats.registered_images, 3);
  EXPECT_EQ(r.stats.total_images, 5);
  EXPECT_GT(r.stats.points, 50u);
  fs::remove_all(scene);
}

}  // namespace
}  // namespace prism3d::sfm
