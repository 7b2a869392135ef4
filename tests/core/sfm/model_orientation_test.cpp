// COLMAP models of EXIF-rotated JPEGs: the rotated model must project a 3-D point where the
// pipeline's own decoder (EXIF Orientation applied) shows it, and leave upright images alone.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/io/image.hpp"
#include "core/sfm/model_orientation.hpp"
#include "tests/core/io/exif_jpeg.hpp"

namespace prism3d::sfm {
namespace {
namespace fs = std::filesystem;
using math::CameraModel;

struct Scratch {
  fs::path dir;
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir =
        fs::temp_directory_path() / ("prism3d_orient_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

constexpr int kW = 96, kH = 64;

math::CameraIntrinsics camera(CameraModel model) {
  math::CameraIntrinsics c;
  c.camera_id = 1;
  c.model = model;
  c.width = kW, c.height = kH;
  if (model == CameraModel::kPinhole) c.params = {80.0, 92.0, 47.3, 30.9};
  if (model == CameraModel::kSimpleRadial) c.params = {85.0, 47.3, 30.9, -0.08};
  if (model == CameraModel::kOpenCV) c.params = {80.0, 92.0, 47.3, 30.9, -0.08, 0.01, 0.001, 0.002};
  return c;
}

Eigen::Vector2d project(const math::CameraIntrinsics& c, const io::ColmapImage& im, const Eigen::Vector3d& X) {
  const Eigen::Quaterniond q(im.qvec[0], im.qvec[1], im.qvec[2], im.qvec[3]);
  const Eigen::Vector3d p = q.toRotationMatrix() * X + im.tvec;
  const double u = p.x() / p.z(), v = p.y() / p.z();
  if (c.model == CameraModel::kPinhole) return {c.params[0] * u + c.params[2], c.params[1] * v + c.params[3]};
  const double d = 1 + c.params[3] * (u * u + v * v);
  return {c.params[0] * u * d + c.params[1], c.params[0] * v * d + c.params[2]};
}

io::ColmapImage image(std::uint32_t id, const std::string& name, std::uint32_t camera_id) {
  io::ColmapImage im;
  im.image_id = id;
  im.name = name;
  im.camera_id = camera_id;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.07 * id, Eigen::Vector3d(0.3, 1, 0.2).normalized()));
  im.qvec = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  im.tvec = Eigen::Vector3d(0.05 * id, -0.02, 0.1);
  return im;
}

// A stored (un-rotated) JPEG with one bright blob where `xy` is, tagged with `orientation`.
void write_photo(const fs::path& path, const Eigen::Vector2d& xy, int orientation) {
  cv::Mat m(kH, kW, CV_8UC3);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const double dx = x + 0.5 - xy.x(), dy = y + 0.5 - xy.y();
      const auto v = cv::saturate_cast<uchar>(250 * std::exp(-(dx * dx + dy * dy) / (2 * 2.0 * 2.0)));
      m.at<cv::Vec3b>(y, x) = cv::Vec3b(v, v, v);
    }
  test::ExifTags t;
  t.orientation = orientation;
  const auto bytes = test::jpeg_with_exif(m, t);
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// Where the pipeline's decoder shows the blob: intensity-weighted centroid, pixel centres at +0.5.
Eigen::Vector2d blob_as_displayed(const fs::path& path, int& width, int& height) {
  const io::Image img = io::read_image(path);
  width = img.width, height = img.height;
  double sx = 0, sy = 0, s = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double v = std::max(0.0, double(img.pixel(x, y)[1]) - 0.02);
      sx += v * (x + 0.5), sy += v * (y + 0.5), s += v;
    }
  return {sx / s, sy / s};
}

class ModelOrientation : public ::testing::TestWithParam<std::tuple<int, CameraModel>> {};

TEST_P(ModelOrientation, RotatedModelProjectsWhereTheDecoderShowsThePoint) {
  const auto [orientation, model_kind] = GetParam();
  Scratch s;
  io::ColmapModel m;
  m.cameras[1] = camera(model_kind);
  const Eigen::Vector3d X(0.31, -0.12, 2.4);
  io::ColmapImage im = image(1, "a.jpg", 1);
  const Eigen::Vector2d stored = project(m.cameras[1], im, X);
  im.xys = {stored};
  im.point3d_ids = {7};
  m.images[1] = im;
  write_photo(s.dir / "a.jpg", stored, orientation);

  const OrientationReport r = orient_model_to_exif(m, s.dir);
  EXPECT_EQ(r.images_rotated, orientation == 1 ? 0 : 1);
  const io::ColmapImage& out = m.images.at(1);
  const math::CameraIntrinsics& cam = m.cameras.at(out.camera_id);
  int w = 0, h = 0;
  const Eigen::Vector2d shown = blob_as_displayed(s.dir / "a.jpg", w, h);
  EXPECT_EQ(int(cam.width), w);
  EXPECT_EQ(int(cam.height), h);
  const Eigen::Vector2d projected = project(cam, out, X);
  // The decoder's image, 8-bit JPEG: the blob's centroid to a fifth of a pixel.
  EXPECT_NEAR(projected.x(), shown.x(), 0.2) << "orientation " << orientation;
  EXPECT_NEAR(projected.y(), shown.y(), 0.2) << "orientation " << orientation;
  // The observation moved with the image, exactly.
  EXPECT_NEAR((out.xys[0] - projected).norm(), 0.0, 1e-9);
  EXPECT_EQ(m.cameras.size(), 1u);  // the old camera, no longer used, is gone
}

INSTANTIATE_TEST_SUITE_P(Orientations, ModelOrientation,
                         ::testing::Combine(::testing::Values(1, 3, 6, 8),
                                            ::testing::Values(CameraModel::kPinhole, CameraModel::kSimpleRadial)));

TEST(ModelOrientationFolder, SharedCameraSplitsOnlyForTheRotatedImage) {
  Scratch s;
  io::ColmapModel m;
  m.cameras[1] = camera(CameraModel::kPinhole);
  const Eigen::Vector3d X(-0.2, 0.1, 2.0);
  for (std::uint32_t id : {1u, 2u}) {
    io::ColmapImage im = image(id, "p" + std::to_string(id) + ".jpg", 1);
    im.xys = {project(m.cameras[1], im, X)};
    im.point3d_ids = {3};
    write_photo(s.dir / im.name, im.xys[0], id == 1 ? 1 : 6);
    m.images[id] = im;
  }
  const io::ColmapModel before = m;
  const OrientationReport r = orient_model_to_exif(m, s.dir);
  EXPECT_EQ(r.images_rotated, 1);
  EXPECT_EQ(r.cameras_added, 1);
  ASSERT_EQ(m.cameras.size(), 2u);
  EXPECT_EQ(m.images.at(1).camera_id, 1u);  // the upright image keeps its camera, bit for bit
  EXPECT_EQ(m.images.at(1).qvec, before.images.at(1).qvec);
  EXPECT_EQ(m.images.at(1).xys[0], before.images.at(1).xys[0]);
  EXPECT_EQ(m.cameras.at(1).params, before.cameras.at(1).params);
  const auto& rotated = m.cameras.at(m.images.at(2).camera_id);
  EXPECT_EQ(rotated.width, std::uint64_t(kH));
  EXPECT_EQ(rotated.params[0], 92.0);  // fx and fy swap with the axes
  EXPECT_EQ(rotated.params[1], 80.0);
}

TEST(ModelOrientationFolder, DetectedFrameLeavesAModelOfTheDisplayedImagesAlone) {
  Scratch s;
  io::ColmapModel m;
  math::CameraIntrinsics c = camera(CameraModel::kSimpleRadial);
  std::swap(c.width, c.height);  // made on the displayed (portrait) images already
  m.cameras[1] = c;
  io::ColmapImage im = image(1, "a.jpg", 1);
  im.xys = {Eigen::Vector2d(10, 20)};
  im.point3d_ids = {1};
  m.images[1] = im;
  write_photo(s.dir / "a.jpg", Eigen::Vector2d(40, 30), 6);
  const io::ColmapModel before = m;
  EXPECT_EQ(orient_model_to_exif(m, s.dir, ModelFrame::kDetected).images_rotated, 0);
  EXPECT_EQ(m.images.at(1).xys[0], before.images.at(1).xys[0]);
  // The same model taken as stored (what COLMAP 3.8 writes) would be rotated.
  EXPECT_EQ(orient_model_to_exif(m, s.dir, ModelFrame::kStored).images_rotated, 1);
}

TEST(ModelOrientationFolder, MirroredOrTangentialCasesAreNamedErrors) {
  Scratch s;
  io::ColmapModel m;
  m.cameras[1] = camera(CameraModel::kPinhole);
  io::ColmapImage im = image(1, "mirror.jpg", 1);
  m.images[1] = im;
  write_photo(s.dir / "mirror.jpg", Eigen::Vector2d(40, 30), 2);
  try {
    orient_model_to_exif(m, s.dir);
    FAIL() << "a mirrored photo was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("mirror.jpg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mirror image"), std::string::npos) << e.what();
  }
  io::ColmapModel o;
  o.cameras[1] = camera(CameraModel::kOpenCV);
  o.images[1] = image(1, "side.jpg", 1);
  write_photo(s.dir / "side.jpg", Eigen::Vector2d(40, 30), 8);
  try {
    orient_model_to_exif(o, s.dir);
    FAIL() << "an OPENCV camera was rotated";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("side.jpg"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("OPENCV"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace prism3d::sfm
