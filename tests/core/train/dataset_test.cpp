#include "core/train/dataset.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/common/error.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"

namespace fs = std::filesystem;
using namespace prism3d;

namespace {

struct TempScene {
  fs::path dir;
  TempScene() {
    dir = fs::temp_directory_path() / ("prism3d_ds_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir / "images");
  }
  ~TempScene() { fs::remove_all(dir); }
};

io::Image gradient(int w, int h) {
  io::Image im;
  im.width = w, im.height = h;
  im.data.resize(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) im.pixel(x, y)[c] = static_cast<float>((x + y + c) % 7) / 6.0f;
  return im;
}

io::ColmapModel model_for(const std::vector<std::string>& names, int w, int h) {
  io::ColmapModel m;
  math::CameraIntrinsics cam;
  cam.camera_id = 1;
  cam.model = math::CameraModel::kPinhole;
  cam.width = w, cam.height = h;
  cam.params = {50, 52, w / 2.0, h / 2.0};
  m.cameras[1] = cam;
  std::uint32_t id = 1;
  for (const auto& n : names) {
    io::ColmapImage im;
    im.image_id = id;
    im.camera_id = 1;
    im.name = n;
    im.tvec = Eigen::Vector3d(0.1 * id, 0, 0);
    m.images[id++] = im;
  }
  io::ColmapPoint3D p;
  p.point3d_id = 1;
  p.xyz = Eigen::Vector3d(0, 0, 3);
  p.rgb = {10, 20, 30};
  m.points[1] = p;
  return m;
}

TEST(TrainDataset, LoadsImportedModelAndDownsamples) {
  TempScene s;
  for (const char* n : {"b.png", "a.png", "c.png"}) io::write_image(s.dir / "images" / n, gradient(40, 30));
  io::write_colmap_model_text(model_for({"a.png", "b.png"}, 40, 30), s.dir / "sparse" / "0");
  auto ds = train::load_train_dataset(s.dir, train::InitSource::kImport, 2);
  ASSERT_EQ(ds.views.size(), 2u);  // c.png is not registered: not trained on
  EXPECT_EQ(ds.views[0].name, "a.png");
  EXPECT_EQ(ds.camera.width, 20);
  EXPECT_EQ(ds.camera.height, 15);
  EXPECT_DOUBLE_EQ(ds.camera.fx, 25);
  EXPECT_DOUBLE_EQ(ds.camera.cy, 7.5);
  EXPECT_EQ(ds.points.size(), 1u);
  // COLMAP stores world-to-camera: the camera centre of t = (0.1, 0, 0), R = I is (-0.1, 0, 0).
  EXPECT_NEAR(ds.views[0].T_wc_init(0, 3), -0.1, 1e-12);
}

// --max-image-mb: checked from the headers before decoding; the message says what is needed.
TEST(TrainDataset, ImageMemoryLimitIsAClearError) {
  TempScene s;
  for (const char* n : {"a.png", "b.png"}) io::write_image(s.dir / "images" / n, gradient(40, 30));
  io::write_colmap_model_text(model_for({"a.png", "b.png"}, 40, 30), s.dir / "sparse" / "0");
  // 2 images x 40x30 x 3 floats = 28800 bytes at downsample 1, 7200 at 2.
  EXPECT_NO_THROW(train::load_train_dataset(s.dir, train::InitSource::kImport, 1, {}, 28800));
  EXPECT_NO_THROW(train::load_train_dataset(s.dir, train::InitSource::kImport, 2, {}, 7200));
  try {
    train::load_train_dataset(s.dir, train::InitSource::kImport, 1, {}, 28799);
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("images"), std::string::npos) << m;
    EXPECT_NE(m.find("--max-image-mb"), std::string::npos) << m;
    EXPECT_NE(m.find("--downsample 1"), std::string::npos) << m;
  }
}

TEST(TrainDataset, ErrorsNameTheProblem) {
  TempScene s;
  io::write_image(s.dir / "images" / "a.png", gradient(40, 30));
  try {
    train::load_train_dataset(s.dir, train::InitSource::kImport, 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sparse"), std::string::npos) << e.what();
  }
  io::write_colmap_model_text(model_for({"a.png"}, 64, 48), s.dir / "sparse");
  try {
    train::load_train_dataset(s.dir, train::InitSource::kImport, 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("64x48"), std::string::npos) << e.what();
  }
  io::write_colmap_model_text(model_for({"zzz.png"}, 40, 30), s.dir / "sparse");
  EXPECT_THROW(train::load_train_dataset(s.dir, train::InitSource::kImport, 1), Error);
  EXPECT_THROW(train::load_train_dataset(s.dir / "nope", train::InitSource::kImport, 1), Error);
  EXPECT_THROW(from_string<train::InitSource>("magic"), Error);  // an unknown --init never reaches the loader
}

// A SIMPLE_RADIAL model (what COLMAP's mapper estimates) is trained on undistorted images: pixel
// (x, y) of the loaded image shows what the pinhole camera of the same f, cx, cy sees there.
TEST(TrainDataset, DistortedCameraImagesAreUndistorted) {
  TempScene s;
  const int w = 80, h = 60;
  const double f = 70, cx = 40, cy = 30, k = 0.25;
  // The scene as the ideal pinhole sees it, in COLMAP pixel coordinates (centres at +0.5).
  auto ideal = [](double x, double y, int c) { return 0.5 + 0.4 * std::sin(0.3 * x + 0.7 * c) * std::cos(0.2 * y); };
  io::Image distorted;
  distorted.width = w, distorted.height = h;
  distorted.data.resize(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // Distorted normalized point -> undistorted one (fixed point of u = m / (1 + k |u|^2)).
      const double mx = (x + 0.5 - cx) / f, my = (y + 0.5 - cy) / f;
      double ux = mx, uy = my;
      for (int it = 0; it < 50; ++it) {
        const double d = 1 + k * (ux * ux + uy * uy);
        ux = mx / d, uy = my / d;
      }
      for (int c = 0; c < 3; ++c) distorted.pixel(x, y)[c] = float(ideal(f * ux + cx, f * uy + cy, c));
    }
  for (const char* n : {"a.png", "b.png"}) io::write_image(s.dir / "images" / n, distorted);
  io::ColmapModel m = model_for({"a.png", "b.png"}, w, h);
  m.cameras[1].model = math::CameraModel::kSimpleRadial;
  m.cameras[1].params = {f, cx, cy, k};
  io::write_colmap_model_text(m, s.dir / "sparse" / "0");
  const auto ds = train::load_train_dataset(s.dir, train::InitSource::kImport, 1);
  ASSERT_EQ(ds.views.size(), 2u);
  EXPECT_DOUBLE_EQ(ds.camera.fx, f);
  EXPECT_DOUBLE_EQ(ds.camera.fy, f);
  double err_loaded = 0, err_raw = 0;
  for (int y = 8; y < h - 8; ++y)
    for (int x = 8; x < w - 8; ++x)
      for (int c = 0; c < 3; ++c) {
        const double want = ideal(x + 0.5, y + 0.5, c);
        err_loaded = std::max(err_loaded, std::abs(ds.views[0].image.pixel(x, y)[c] - want));
        err_raw = std::max(err_raw, std::abs(distorted.pixel(x, y)[c] - want));
      }
  EXPECT_LT(err_loaded, 0.02);  // 8-bit PNG and bilinear resampling
  EXPECT_GT(err_raw, 0.1);      // the distortion is visible where it is not undone
  // A sharp image of the same camera (gt/sharp, what the deblurred render is scored against)
  // goes through the same lens correction.
  EXPECT_EQ(train::view_image(s.dir / "images" / "a.png", ds).data, ds.views[0].image.data);
  ASSERT_FALSE(ds.distortion.empty());
  EXPECT_DOUBLE_EQ(ds.distortion[0], k);
}

}  // namespace

namespace {

// The working training resolution: --downsample raised until the longest side is at most
// --max-train-side (photos of 6-24 MP train at about 1000 px by default).
TEST(TrainDataset, TrainingFactorCapsTheLongestSide) {
  EXPECT_EQ(train::training_factor(480, 320, 2, 1000), 2);    // small scenes: --downsample as given
  EXPECT_EQ(train::training_factor(2832, 2128, 2, 1000), 3);  // 944 x 709
  EXPECT_EQ(train::training_factor(4032, 3024, 1, 1000), 5);  // 806 x 604
  EXPECT_EQ(train::training_factor(6000, 4000, 2, 1000), 6);  // 1000 x 666
  EXPECT_EQ(train::training_factor(6000, 4000, 8, 1000), 8);  // a larger factor stays
  EXPECT_EQ(train::training_factor(6000, 4000, 1, 0), 1);     // 0: no cap
}

// A folder of photos without images/ trains as it is; the cap sets the factor and the camera.
TEST(TrainDataset, PhotosFolderWithTheSideCap) {
  TempScene s;
  fs::remove_all(s.dir / "images");
  for (const char* n : {"a.jpg", "b.jpg"}) io::write_image(s.dir / n, gradient(40, 30));
  io::write_colmap_model_text(model_for({"a.jpg", "b.jpg"}, 40, 30), s.dir / "sparse" / "0");
  const auto ds = train::load_train_dataset(s.dir, train::InitSource::kImport, 1, {}, 0, 15);
  EXPECT_EQ(ds.downsample, 3);
  ASSERT_EQ(ds.views.size(), 2u);
  EXPECT_EQ(ds.views[0].image.width, 13);
  EXPECT_EQ(ds.views[0].image.height, 10);
  EXPECT_NEAR(ds.camera.fx, 50.0 / 3, 1e-9);
  EXPECT_EQ(train::load_train_dataset(s.dir, train::InitSource::kImport, 1, {}, 0, 0).downsample, 1);
}

}  // namespace
