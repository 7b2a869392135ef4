#include "core/train/dataset.hpp"

#include <gtest/gtest.h>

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
  auto ds = train::load_train_dataset(s.dir, "import", 2);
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
  EXPECT_NO_THROW(train::load_train_dataset(s.dir, "import", 1, {}, 28800));
  EXPECT_NO_THROW(train::load_train_dataset(s.dir, "import", 2, {}, 7200));
  try {
    train::load_train_dataset(s.dir, "import", 1, {}, 28799);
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
    train::load_train_dataset(s.dir, "import", 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sparse"), std::string::npos) << e.what();
  }
  io::write_colmap_model_text(model_for({"a.png"}, 64, 48), s.dir / "sparse");
  try {
    train::load_train_dataset(s.dir, "import", 1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("a.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("64x48"), std::string::npos) << e.what();
  }
  io::write_colmap_model_text(model_for({"zzz.png"}, 40, 30), s.dir / "sparse");
  EXPECT_THROW(train::load_train_dataset(s.dir, "import", 1), Error);
  EXPECT_THROW(train::load_train_dataset(s.dir / "nope", "import", 1), Error);
  EXPECT_THROW(train::load_train_dataset(s.dir, "magic", 1), Error);
}

}  // namespace
