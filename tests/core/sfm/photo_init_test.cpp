// What the builtin SfM takes from a folder of photos: the EXIF focal prior (both tag sets, the
// rotation followed), the reduced decode and the model scaled back to full size, bad folders
// named by file, and lens distortion estimated from images rendered with a known k1.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/error.hpp"
#include "core/io/image.hpp"
#include "core/io/scene.hpp"
#include "core/sfm/exif.hpp"
#include "core/sfm/init_images.hpp"
#include "core/sfm/initialize.hpp"
#include "synthetic_room.hpp"
#include "tests/core/io/exif_jpeg.hpp"

namespace prism3d::sfm {
namespace {
namespace fs = std::filesystem;
using prism3d::test::ExifTags;

struct Scratch {
  fs::path dir;
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() / ("prism3d_photo_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

void write_bytes(const fs::path& p, const std::vector<unsigned char>& b) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

io::ExifInfo exif_of(const ExifTags& t) {
  const auto j = prism3d::test::jpeg_with_exif(cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)), t);
  return io::read_exif(j.data(), j.size());
}

TEST(FocalPrior, FocalLengthWithThePixelPitchScaledToTheImageWidth) {
  // A phone: 4.25 mm lens on a 6.4 mm wide sensor of 4000 px (FocalPlaneXResolution in inches).
  ExifTags t;
  t.focal_mm = {{425, 100}};
  t.focal_plane_x_res = {{4000 * 254, 64}};  // px per inch: 4000 px / (6.4 mm / 25.4)
  t.focal_plane_unit = 2;
  t.pixel_x_dimension = 4000;
  t.focal_35mm = 26;                      // ignored: the physical tags come first
  const double full = 4.25 * 4000 / 6.4;  // 2656.25 px
  auto f = focal_prior(exif_of(t), 4000, 3000);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->px, full, 1e-9);
  EXPECT_NE(f->source.find("FocalLength 4.25 mm"), std::string::npos) << f->source;
  // The same file resized to 1000 px wide by a tool that kept the EXIF.
  EXPECT_NEAR(focal_prior(exif_of(t), 1000, 750)->px, full / 4, 1e-9);
  // Without PixelXDimension the pitch is taken as the file's own.
  t.pixel_x_dimension.reset();
  EXPECT_NEAR(focal_prior(exif_of(t), 4000, 3000)->px, full, 1e-9);
  // In mm and cm.
  t.focal_plane_x_res = {{4000 * 10, 64}};
  t.focal_plane_unit = 4;
  EXPECT_NEAR(focal_prior(exif_of(t), 4000, 3000)->px, full, 1e-9);
  t.focal_plane_x_res = {{4000 * 100, 64}};
  t.focal_plane_unit = 3;
  EXPECT_NEAR(focal_prior(exif_of(t), 4000, 3000)->px, full, 1e-9);
}

TEST(FocalPrior, ThirtyFiveMmEquivalentByTheDiagonal) {
  ExifTags t;
  t.focal_35mm = 26;
  // 3:2 like the film: the diagonal rule is the 36 mm width rule.
  EXPECT_NEAR(focal_prior(exif_of(t), 6000, 4000)->px, 26.0 / 36 * 6000, 1e-9);
  // 4:3 (phones): 26 mm x diagonal 5000 px / 43.27 mm.
  EXPECT_NEAR(focal_prior(exif_of(t), 4000, 3000)->px, 26.0 * 5000 / std::hypot(36.0, 24.0), 1e-9);
  // Neither tag set (FocalLength alone has no pixel pitch): no prior.
  ExifTags none;
  none.focal_mm = {{5, 1}};
  EXPECT_FALSE(focal_prior(exif_of(none), 4000, 3000));
  EXPECT_FALSE(focal_prior(io::ExifInfo{}, 4000, 3000));
}

TEST(FocalPrior, FollowsTheOrientation) {
  // Orientation 6: the stored 4000 x 3000 photo is shown 3000 x 4000; the pitch is along the stored width.
  for (int o : {1, 3, 6, 8}) {
    ExifTags t;
    t.orientation = o;
    t.focal_mm = {{425, 100}};
    t.focal_plane_x_res = {{4000 * 10, 64}};
    t.focal_plane_unit = 4;
    t.pixel_x_dimension = 4000;
    const bool swap = o >= 5;
    const int w = swap ? 750 : 1000, h = swap ? 1000 : 750;  // displayed, resized to 1/4
    EXPECT_NEAR(focal_prior(exif_of(t), w, h)->px, 4.25 * 4000 / 6.4 / 4, 1e-9) << o;
    t.focal_plane_x_res.reset();
    t.focal_35mm = 26;
    EXPECT_NEAR(focal_prior(exif_of(t), w, h)->px, 26.0 * 1250 / std::hypot(36.0, 24.0), 1e-9) << o;
  }
}

// 2 x 2 reduction of 128 x 96 JPEGs (min side 64); the focal prior from the first; the model of
// the reduced images scaled back: cameras, observations and errors in full-size pixels.
TEST(InitImages, ReducedDecodeFocalAndModelScale) {
  Scratch s;
  ExifTags t;
  t.focal_35mm = 36;
  t.make = "Testcam";
  cv::Mat m(96, 128, CV_8UC3);
  cv::randu(m, 0, 255);
  for (int k = 0; k < 3; ++k)
    write_bytes(s.dir / ("p" + std::to_string(k) + ".jpg"), prism3d::test::jpeg_with_exif(m, t));
  const auto paths = io::list_images(s.dir);
  EXPECT_EQ(load_init_images(paths, 65).factor, 1);  // the longest side stays at least 65: 128 / 2 is less
  const InitImages r = load_init_images(paths, 64);
  EXPECT_EQ(r.factor, 2);
  ASSERT_EQ(r.images.size(), 3u);
  EXPECT_EQ(r.images[0].width, 64);
  EXPECT_EQ(r.images[0].height, 48);
  EXPECT_EQ(r.full_width, 128);
  ASSERT_TRUE(r.focal);
  EXPECT_NEAR(r.focal->px, 36.0 * 160 / std::hypot(36.0, 24.0), 1e-9);
  EXPECT_TRUE(r.camera_exif);
  EXPECT_EQ(load_init_images(paths, 0).factor, 1);

  io::ColmapModel model;
  model.cameras[1] = {1, math::CameraModel::kSimpleRadial, 64, 48, {70, 32, 24, -0.1}};
  io::ColmapImage im;
  im.image_id = 1;
  im.camera_id = 1;
  im.name = "p0.jpg";
  im.xys = {{10, 20}};
  im.point3d_ids = {1};
  model.images[1] = im;
  io::ColmapPoint3D p;
  p.error = 0.5;
  model.points[1] = p;
  scale_model_to_full(model, 2, 128, 96);
  const auto& cam = model.cameras.at(1);
  EXPECT_EQ(cam.width, 128u);
  EXPECT_EQ(cam.height, 96u);
  EXPECT_DOUBLE_EQ(cam.params[0], 140);
  EXPECT_DOUBLE_EQ(cam.params[1], 64);
  EXPECT_DOUBLE_EQ(cam.params[2], 48);
  EXPECT_DOUBLE_EQ(cam.params[3], -0.1);  // normalised coordinates: size-free
  EXPECT_EQ(model.images.at(1).xys[0], Eigen::Vector2d(20, 40));
  EXPECT_DOUBLE_EQ(model.points.at(1).error, 1.0);
}

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(InitImages, CorruptOrMixedSizedPhotosAreNamed) {
  Scratch s;
  cv::Mat m(48, 64, CV_8UC3);
  cv::randu(m, 0, 255);
  for (int k = 0; k < 3; ++k) cv::imwrite((s.dir / ("p" + std::to_string(k) + ".jpg")).string(), m);
  // A file cut short among good ones (a copy interrupted).
  std::vector<unsigned char> bytes;
  cv::imencode(".jpg", m, bytes);
  bytes.resize(bytes.size() / 2);
  write_bytes(s.dir / "p1.jpg", bytes);
  std::string e = error_of([&] { load_init_images(io::list_images(s.dir), 0); });
  EXPECT_NE(e.find("p1.jpg"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // Garbage with a JPEG name.
  write_bytes(s.dir / "p1.jpg", {0xFF, 0xD8, 0xFF, 0x00, 0x12, 0x34});
  e = error_of([&] { load_init_images(io::list_images(s.dir), 0); });
  EXPECT_NE(e.find("p1.jpg"), std::string::npos) << e;
  // A photo of another size.
  cv::imwrite((s.dir / "p1.jpg").string(), cv::Mat(64, 48, CV_8UC3, cv::Scalar(5, 5, 5)));
  e = error_of([&] { load_init_images(io::list_images(s.dir), 0); });
  EXPECT_NE(e.find("p1.jpg: image is 48x64"), std::string::npos) << e;
  EXPECT_NE(e.find("like p0.jpg"), std::string::npos) << e;
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 0) << e;
}

// The room rendered through a SIMPLE_RADIAL lens: a pixel's ray is its normalised coordinate
// with the distortion x_d = x_u (1 + k1 |x_u|^2) inverted.
io::Image render_distorted(const test::SyntheticRoom& room, const test::PinholeView& v, int W, int H, double f,
                           double k1) {
  io::Image img;
  img.width = W;
  img.height = H;
  img.data.assign(size_t(W) * H * 3, 0.f);
  const int ss = 2;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      Eigen::Vector3d acc = Eigen::Vector3d::Zero();
      for (int sy = 0; sy < ss; ++sy)
        for (int sx = 0; sx < ss; ++sx) {
          const Eigen::Vector2d d((x + (sx + 0.5) / ss - W / 2.0) / f, (y + (sy + 0.5) / ss - H / 2.0) / f);
          Eigen::Vector2d u = d;
          for (int it = 0; it < 30; ++it) u = d / (1 + k1 * u.squaredNorm());
          const Eigen::Vector3d dir = v.R.transpose() * Eigen::Vector3d(u.x(), u.y(), 1).normalized();
          if (const auto hit = room.intersect(v.centre(), dir)) acc += room.colour(hit->first, hit->second);
        }
      for (int c = 0; c < 3; ++c) img.pixel(x, y)[c] = float(acc(c) / (ss * ss));
    }
  return img;
}

// Panning views: the same wall points cross the image from the centre to the corners, where a
// barrel lens moves them by several pixels. Written as JPEGs whose EXIF names a camera, so
// initialize() picks SIMPLE_RADIAL by itself.
TEST(LensDistortion, PhotosFromACameraGetSimpleRadialAndAKnownK1) {
  constexpr int W = 160, H = 120, n = 7;
  constexpr double f = 128, k1 = -0.15;  // corners: r^2 = 0.61, moved inwards by 9 %
  Scratch s;
  fs::create_directories(s.dir / "images");
  test::SyntheticRoom room;
  ExifTags tags;
  tags.make = "Testcam";
  for (int k = 0; k < n; ++k) {
    const double a = double(k) / (n - 1) - 0.5;
    const auto v = test::look_at({0.8 * a, 0.1 * std::sin(2 * a), -0.5}, {3.0 * a, 0.3 * std::cos(3 * a), 5.0});
    const io::Image img = render_distorted(room, v, W, H, f, k1);
    cv::Mat rgb(H, W, CV_32FC3, const_cast<float*>(img.data.data())), bgr, bgr8;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    bgr.convertTo(bgr8, CV_8UC3, 255.0);
    write_bytes(s.dir / "images" / ("v" + std::to_string(k) + ".jpg"), prism3d::test::jpeg_with_exif(bgr8, tags));
  }
  InitOptions o;
  o.quiet = true;
  o.threads = 2;
  const InitResult radial = initialize(s.dir, o);
  o.reconstruction.camera_from_exif = false;  // what --camera pinhole sets
  const InitResult pinhole = initialize(s.dir, o);
  ASSERT_EQ(radial.stats.registered_images, n);
  const auto& cam = radial.model.cameras.at(1);
  ASSERT_EQ(cam.model, math::CameraModel::kSimpleRadial);
  EXPECT_EQ(pinhole.model.cameras.at(1).model, math::CameraModel::kPinhole);
  EXPECT_NEAR(cam.params[3], k1, 0.02) << "f " << cam.params[0];
  EXPECT_NEAR(cam.params[0], f, 0.03 * f);
  EXPECT_LT(radial.stats.mean_reprojection_error_px, 0.8 * pinhole.stats.mean_reprojection_error_px)
      << "pinhole " << pinhole.stats.mean_reprojection_error_px;
}

}  // namespace
}  // namespace prism3d::sfm
