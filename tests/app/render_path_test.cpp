// `prism3d render --path`: the fly-through video opens with OpenCV and has the frames asked for,
// at the (even) size asked for; its first frame is the first view; a folder gets PNG frames; a
// run folder follows its own poses; bad requests are usage errors.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <opencv2/videoio.hpp>

#include "app/command.hpp"
#include "app/commands/render_path.hpp"
#include "core/io/colmap_model.hpp"
#include "core/io/image.hpp"
#include "core/io/ply.hpp"
#include "core/io/tum.hpp"
#include "core/io/video.hpp"
#include "tests/ui/test_scene.hpp"

namespace prism3d::app {
namespace {
namespace fs = std::filesystem;

// Four cameras on a small arc near the origin, all looking into the test scene (z 2.5..5.5).
io::ColmapModel arc_model(int w, int h) {
  io::ColmapModel m;
  math::CameraIntrinsics cam;
  cam.model = math::CameraModel::kPinhole;
  cam.width = std::uint64_t(w);
  cam.height = std::uint64_t(h);
  cam.params = {0.9 * w, 0.9 * w, 0.5 * w, 0.5 * h};
  m.cameras[1] = cam;
  for (int k = 0; k < 4; ++k) {
    io::ColmapImage im;
    im.image_id = std::uint32_t(k + 1);
    im.camera_id = 1;
    im.name = "view_" + std::to_string(k) + ".png";
    const Eigen::Matrix3d R_cw = Eigen::AngleAxisd(0.04 * (k - 1.5), Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Quaterniond q(R_cw.transpose());  // world -> camera
    im.qvec = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
    im.tvec = -(R_cw.transpose() * Eigen::Vector3d(0.15 * (k - 1.5), 0.02 * k, 0));
    m.images[im.image_id] = im;
  }
  return m;
}

int run(std::vector<std::string> tokens) {
  Args a(std::move(tokens));
  try {
    return find_command("render")->run(a);
  } catch (const UsageError&) {
    return 2;
  } catch (const Error&) {
    return 1;
  }
}

struct Fixture {
  fs::path dir, ply, model;
};

Fixture make_fixture(const std::string& name) {
  Fixture f;
  f.dir = fs::path(PRISM3D_BINARY_DIR) / ("app_render_path_" + name);
  fs::remove_all(f.dir);
  fs::create_directories(f.dir);
  f.ply = f.dir / "scene.ply";
  io::write_gaussian_ply(f.ply, ui::test::make_scene(300, 5));
  f.model = f.dir / "sparse";
  io::write_colmap_model_text(arc_model(64, 48), f.model);
  return f;
}

double mean_abs(const io::Image& a, const io::Image& b) {
  double s = 0;
  for (size_t i = 0; i < a.data.size(); ++i) s += std::abs(a.data[i] - b.data[i]);
  return s / double(a.data.size());
}

io::Image first_frame(const fs::path& video) {
  cv::VideoCapture cap(video.string(), cv::CAP_FFMPEG);
  cv::Mat m;
  EXPECT_TRUE(cap.read(m));
  io::Image img;
  img.width = m.cols;
  img.height = m.rows;
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      for (int c = 0; c < 3; ++c) img.data.push_back(m.at<cv::Vec3b>(y, x)[2 - c] / 255.0f);
  return img;
}

TEST(RenderPath, InterpolateWritesAVideoOfNFramesStartingAtTheFirstView) {
  const Fixture f = make_fixture("interpolate");
  const fs::path mp4 = f.dir / "fly.mp4";
  ASSERT_EQ(run({f.ply.string(), "--camera", f.model.string(), "--path", "interpolate", "--frames", "12", "--out",
                 mp4.string(), "--threads", "1", "--quiet"}),
            0);
  const io::VideoInfo info = io::read_video_info(mp4);
  EXPECT_EQ(info.frames, 12);
  EXPECT_EQ(info.width, 64);
  EXPECT_EQ(info.height, 48);
  // No temporary file is left next to it.
  for (const auto& e : fs::directory_iterator(f.dir)) EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
  // Frame 0 is view_0 as `render --camera` draws it (up to the codec's loss), and not blank.
  ASSERT_EQ(run({f.ply.string(), "--camera", f.model.string(), "--out", (f.dir / "views").string(), "--threads", "1",
                 "--quiet"}),
            0);
  const io::Image want = io::read_image(f.dir / "views" / "view_0.png");
  const io::Image got = first_frame(mp4);
  ASSERT_EQ(got.width, want.width);
  double lo = 1, hi = 0;
  for (float v : want.data) lo = std::min<double>(lo, v), hi = std::max<double>(hi, v);
  EXPECT_GT(hi - lo, 0.3);
  EXPECT_LT(mean_abs(got, want), 0.04);
  const io::Image last = io::read_image(f.dir / "views" / "view_3.png");
  EXPECT_GT(mean_abs(got, last), 2 * mean_abs(got, want));  // the path moves
}

TEST(RenderPath, OrbitRoundsAVideoSizeToEvenAndAFolderGetsPngs) {
  const Fixture f = make_fixture("orbit");
  const fs::path mp4 = f.dir / "orbit.mp4";
  ASSERT_EQ(run({f.ply.string(), "--camera", f.model.string(), "--path", "orbit", "--frames", "7", "--size", "51x37",
                 "--out", mp4.string(), "--threads", "1", "--quiet"}),
            0);
  const io::VideoInfo info = io::read_video_info(mp4);
  EXPECT_EQ(info.frames, 7);
  EXPECT_EQ(info.width, 50);
  EXPECT_EQ(info.height, 36);
  const fs::path frames = f.dir / "frames";
  ASSERT_EQ(run({f.ply.string(), "--camera", f.model.string(), "--path", "orbit", "--frames", "5", "--size", "51x37",
                 "--out", frames.string(), "--threads", "1", "--quiet"}),
            0);
  int n = 0;
  for (const auto& e : fs::directory_iterator(frames)) {
    const io::Image img = io::read_image(e.path());
    EXPECT_EQ(img.width, 51);
    EXPECT_EQ(img.height, 37);
    ++n;
  }
  EXPECT_EQ(n, 5);
}

// A run folder: its point_cloud.ply, the intrinsics of sparse/ and the mid-exposure poses of
// trajectories.tum (u = 0.5 of each image), not sparse/'s initial ones.
TEST(RenderPath, ARunFollowsItsOptimisedMidExposurePoses) {
  const Fixture f = make_fixture("run");
  const fs::path run_dir = f.dir / "run";
  fs::create_directories(run_dir);
  fs::copy_file(f.ply, run_dir / "point_cloud.ply");
  io::ColmapModel initial = arc_model(64, 48);
  const io::ColmapModel optimised = initial;
  for (auto& [id, im] : initial.images) im.tvec += Eigen::Vector3d(0.5, 0, 0);  // far off: must not be used
  io::write_colmap_model_binary(initial, run_dir / "sparse");
  std::string tum;
  int k = 0;
  for (const auto& [id, im] : optimised.images) {
    tum += "# " + std::to_string(k) + " " + im.name + "\n";
    Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
    V.topLeftCorner<3, 3>() = Eigen::Quaterniond(im.qvec[0], im.qvec[1], im.qvec[2], im.qvec[3]).toRotationMatrix();
    V.topRightCorner<3, 1>() = im.tvec;
    Eigen::Matrix4d off = V.inverse();
    off(1, 3) += 0.3;  // u = 0 and 1 are elsewhere
    tum += io::tum_line(k + 0.0, off) + io::tum_line(k + 0.5, V.inverse()) + io::tum_line(k + 1.0, off);
    ++k;
  }
  { std::ofstream(run_dir / "trajectories.tum") << tum; }
  const fs::path mp4 = f.dir / "run.mp4";
  ASSERT_EQ(run({run_dir.string(), "--path", "interpolate", "--frames", "4", "--out", mp4.string(), "--threads", "1",
                 "--quiet"}),
            0);
  ASSERT_EQ(run({f.ply.string(), "--camera", f.model.string(), "--out", (f.dir / "views").string(), "--threads", "1",
                 "--quiet"}),
            0);
  EXPECT_LT(mean_abs(first_frame(mp4), io::read_image(f.dir / "views" / "view_0.png")), 0.04);
}

TEST(RenderPath, BadRequestsAreUsageErrors) {
  const Fixture f = make_fixture("bad");
  EXPECT_EQ(run({f.ply.string(), "--path", "orbit", "--out", (f.dir / "x.mp4").string(), "--quiet"}), 2);
  EXPECT_EQ(run({f.ply.string(), "--camera", f.model.string(), "--path", "spiral", "--out", (f.dir / "x.mp4").string(),
                 "--quiet"}),
            2);
  EXPECT_EQ(run({f.ply.string(), "--camera", f.model.string(), "--path", "orbit", "--frames", "0", "--out",
                 (f.dir / "x.mp4").string(), "--quiet"}),
            2);
  EXPECT_EQ(run({(f.dir / "missing").string(), "--path", "orbit", "--out", (f.dir / "x.mp4").string(), "--quiet"}), 2);
  EXPECT_FALSE(fs::exists(f.dir / "x.mp4"));
}

}  // namespace
}  // namespace prism3d::app
