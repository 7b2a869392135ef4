// Scene folders (docs/formats.md#scene-folder): discovery of every part, the LLFF layout and its conversion to
// OpenCV axes, and the validation errors.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/io/image.hpp"
#include "core/io/llff.hpp"
#include "core/io/npy.hpp"
#include "core/io/scene.hpp"
#include "io_test_util.hpp"

namespace prism3d::io {
namespace {
namespace fs = std::filesystem;
using test::ScratchDir;

void write_images(const fs::path& dir, const std::vector<std::string>& names, int w = 8, int h = 6) {
  Image im;
  im.width = w;
  im.height = h;
  im.data.assign(size_t(w) * h * 3, 0.5f);
  for (const auto& n : names) write_image(dir / n, im);
}

ColmapModel model_for(const std::vector<std::string>& names) {
  ColmapModel m;
  math::CameraIntrinsics cam;
  cam.camera_id = 1;
  cam.model = math::CameraModel::kPinhole;
  cam.width = 8;
  cam.height = 6;
  cam.params = {10, 10, 4, 3};
  m.cameras[1] = cam;
  for (size_t i = 0; i < names.size(); ++i) {
    ColmapImage im;
    im.image_id = static_cast<std::uint32_t>(i + 1);
    im.camera_id = 1;
    im.name = names[i];
    im.tvec = Eigen::Vector3d(0.1 * i, 0, 0);
    m.images[im.image_id] = im;
  }
  return m;
}

TEST(Scene, FullSceneFolder) {
  ScratchDir dir;
  const fs::path s = dir.path();
  write_images(s / "images", {"b.png", "a.png", "c.jpg"});
  test::write_text(s / "images" / "notes.txt", "ignored");
  write_colmap_model_binary(model_for({"a.png", "c.jpg"}), s / "sparse" / "0");
  EventStream ev;
  write_events_txt(s / "events" / "events.txt", ev);
  write_exposures(s / "events" / "exposures.txt", {{"a.png", 0, 0.1}, {"b.png", 0.2, 0.3}});
  write_images(s / "gt" / "sharp", {"a.png", "b.png"});
  write_colmap_model_text(model_for({"a.png", "b.png", "c.jpg"}), s / "gt" / "sparse");
  test::write_text(s / "gt" / "subframes.txt",
                   "# NAME u tx ty tz qx qy qz qw\na.png 1 0 0 0 0 0 0 1\na.png 0 1 2 3 0 0 0.7071067811865476 "
                   "0.7071067811865476\n");
  write_images(s / "gt" / "test" / "images", {"t0.png"});
  write_colmap_model_text(model_for({"t0.png"}), s / "gt" / "test" / "sparse");
  test::write_text(s / "scene.json", R"({"name": "toy", "blur_level": "high", "exposure_s": 0.05, "licence": "CC0"})");

  const SceneFolder f = load_scene(s);
  EXPECT_EQ(f.image_names, (std::vector<std::string>{"a.png", "b.png", "c.jpg"}));
  EXPECT_EQ(f.width, 8);
  EXPECT_EQ(f.height, 6);
  EXPECT_EQ(f.model_source, ModelSource::kColmap);
  EXPECT_EQ(f.model_dir, s / "sparse" / "0");
  ASSERT_TRUE(f.model);
  EXPECT_EQ(f.model->images.size(), 2u);
  ASSERT_TRUE(f.events);
  EXPECT_EQ(f.events->events_file, s / "events" / "events.txt");
  EXPECT_EQ(f.events->exposures.size(), 2u);
  ASSERT_TRUE(f.gt);
  EXPECT_EQ(f.gt->sharp_dir, s / "gt" / "sharp");
  EXPECT_EQ(f.gt->model_dir, s / "gt" / "sparse");
  ASSERT_EQ(f.gt->subframes.at("a.png").size(), 2u);
  const auto& sub = f.gt->subframes.at("a.png");
  EXPECT_EQ(sub[0].u, 0.0);                    // sorted by u
  EXPECT_NEAR(sub[0].c2w(0, 1), -1.0, 1e-12);  // 90° about z, scalar-last quaternion
  EXPECT_EQ(sub[0].c2w(2, 3), 3.0);
  EXPECT_EQ(f.gt->test_images.size(), 1u);
  EXPECT_EQ(f.gt->test_model_dir, s / "gt" / "test" / "sparse");
  ASSERT_TRUE(f.meta);
  EXPECT_EQ(f.meta->name, "toy");
  EXPECT_EQ(f.meta->exposure_s, 0.05);
  EXPECT_EQ(f.meta->licence, "CC0");
  EXPECT_FALSE(f.llff);
}

TEST(Scene, PlainImageFolderAndVggsfmLayout) {
  ScratchDir dir;
  write_images(dir / "images", {"0.png", "1.png"});
  SceneFolder f = load_scene(dir.path());
  EXPECT_EQ(f.model_source, ModelSource::kNone);
  EXPECT_FALSE(f.events || f.gt || f.meta);
  write_colmap_model_text(model_for({"0.png", "1.png"}), dir / "sparse");
  f = load_scene(dir.path());
  EXPECT_EQ(f.model_dir, dir / "sparse");
}

TEST(Scene, ValidationErrors) {
  ScratchDir dir;
  const fs::path s = dir.path();
  test::expect_error([&] { load_scene(s / "nope"); }, {"nope", "not found"});
  test::expect_error([&] { load_scene(s); }, {"images/"});
  fs::create_directories(s / "images");
  test::expect_error([&] { load_scene(s); }, {"no PNG or JPEG"});
  write_images(s / "images", {"a.png", "b.png"});
  write_images(s / "images", {"c.png"}, 9, 6);
  test::expect_error([&] { load_scene(s); }, {"c.png", "9x6", "expected 8x6"});
  fs::remove(s / "images" / "c.png");
  test::write_text(s / "images" / "d.png", "garbage");
  test::expect_error([&] { load_scene(s); }, {"d.png"});
  fs::remove(s / "images" / "d.png");
  write_colmap_model_binary(model_for({"a.png", "zz.png"}), s / "sparse" / "0");
  test::expect_error([&] { load_scene(s); }, {"sparse/0", "'zz.png'", "not in"});
  fs::remove_all(s / "sparse");
  write_exposures(s / "events" / "exposures.txt", {{"a.png", 0, 0.1}});
  test::expect_error([&] { load_scene(s); }, {"events", "events.h5 or events.txt"});
  write_events_txt(s / "events" / "events.txt", EventStream{});
  write_exposures(s / "events" / "exposures.txt", {{"q.png", 0, 0.1}});
  test::expect_error([&] { load_scene(s); }, {"exposures.txt", "'q.png'"});
  fs::remove_all(s / "events");
  test::write_text(s / "gt" / "subframes.txt", "a.png 2 0 0 0 0 0 0 1\n");
  test::expect_error([&] { load_scene(s); }, {"subframes.txt:1:", "u in [0,1]"});
  fs::remove_all(s / "gt");
  test::write_text(s / "scene.json", "{\"name\": }");
  test::expect_error([&] { load_scene(s); }, {"scene.json:1:10"});
}

// Camera looking along world +x (OpenCV axes), centre (1, 2, 3): c2w columns = right, down, forward.
Eigen::Matrix3d looking_along_x() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);  // right
  r.col(1) = Eigen::Vector3d(0, 0, -1);  // down
  r.col(2) = Eigen::Vector3d(1, 0, 0);   // forward
  return r;
}

TEST(Scene, LlffLayoutIsConvertedToOpenCvAxes) {
  ScratchDir dir;
  const fs::path s = dir.path();
  write_images(s / "images", {"000.png", "001.png"});
  write_images(s / "images_test", {"000.png", "001.png"});
  test::write_text(s / "hold=8", "");
  // LLFF rows: columns (down, right, back) of c2w, then t, then hwf = (H, W, f) at 2x resolution.
  const Eigen::Matrix3d r = looking_along_x();
  const Eigen::Vector3d c(1, 2, 3);
  std::vector<double> d;
  for (int i = 0; i < 2; ++i) {
    const double hwf[3] = {12, 16, 20};
    for (int row = 0; row < 3; ++row) {
      d.push_back(r(row, 1));
      d.push_back(r(row, 0));
      d.push_back(-r(row, 2));
      d.push_back(c[row] + i);
      d.push_back(hwf[row]);
    }
    d.push_back(0.5);
    d.push_back(10.0 + i);
  }
  write_npy(s / "poses_bounds.npy", {2, 17}, d);
  const SceneFolder f = load_scene(s);
  EXPECT_EQ(f.model_source, ModelSource::kLlff);
  ASSERT_TRUE(f.llff);
  EXPECT_EQ(f.llff->hold, 8);
  EXPECT_EQ(f.llff->test_images.size(), 2u);
  ASSERT_EQ(f.llff->bounds.size(), 2u);
  EXPECT_EQ(f.llff->bounds[1].second, 11.0);
  ASSERT_TRUE(f.model);
  const auto& cam = f.model->cameras.at(1);
  EXPECT_EQ(cam.params, (std::vector<double>{10, 10, 4, 3}));  // f scaled 16 -> 8 px wide
  const ColmapImage& im = f.model->images.at(2);
  EXPECT_EQ(im.name, "001.png");
  const Eigen::Matrix3d rw2c = Eigen::Quaterniond(im.qvec[0], im.qvec[1], im.qvec[2], im.qvec[3]).toRotationMatrix();
  EXPECT_LT((rw2c - r.transpose()).norm(), 1e-12);
  const Eigen::Vector3d centre = -rw2c.transpose() * im.tvec;
  EXPECT_LT((centre - Eigen::Vector3d(2, 3, 4)).norm(), 1e-12);
  // A point straight ahead of the camera projects to the principal point, in front (z > 0).
  const Eigen::Vector3d p_cam = rw2c * (centre + Eigen::Vector3d(5, 0, 0)) + im.tvec;
  EXPECT_NEAR(p_cam.x(), 0, 1e-12);
  EXPECT_NEAR(p_cam.y(), 0, 1e-12);
  EXPECT_NEAR(p_cam.z(), 5, 1e-12);

  // Inverse direction reproduces the file.
  write_llff_poses(dir / "back", *f.model, f.image_names, f.llff->bounds);
  const NpyArray back = read_npy(dir / "back" / "poses_bounds.npy");
  for (size_t i = 0; i < d.size(); ++i) {
    if (i % 17 != 4 && i % 17 != 9 && i % 17 != 14) {
      EXPECT_NEAR(back.data[i], d[i], 1e-12) << i;
    }
  }
}

TEST(Scene, LlffErrors) {
  ScratchDir dir;
  const fs::path s = dir.path();
  write_images(s / "images", {"000.png", "001.png"});
  write_npy(s / "poses_bounds.npy", {1, 17}, std::vector<double>(17, 1.0));
  test::expect_error([&] { load_scene(s); }, {"poses_bounds.npy", "1 poses", "2 images"});
  write_npy(s / "poses_bounds.npy", {2, 16}, std::vector<double>(32, 1.0));
  test::expect_error([&] { load_scene(s); }, {"poses_bounds.npy", "(N, 17)"});
  std::vector<double> d(34, 1.0);
  write_npy(s / "poses_bounds.npy", {2, 17}, d);
  test::expect_error([&] { load_scene(s); }, {"poses_bounds.npy", "row 0", "not a rotation"});
  d[20] = std::nan("");
  write_npy(s / "poses_bounds.npy", {2, 17}, d);
  test::expect_error([&] { load_scene(s); }, {"row 1", "non-finite"});
  write_npy(s / "poses_bounds.npy", {2, 14}, std::vector<double>(28, 1.0));
  test::expect_error([&] { load_scene(s); }, {"hwf_cxcy.npy"});
}

}  // namespace
}  // namespace prism3d::io
