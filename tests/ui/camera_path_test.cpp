// The studio's fly-through video: keyframes give a smooth path through them, a recording samples
// the viewport at the video's frame rate, and the render job writes a video with the path's
// frames (the first frame shows the first keyframe's view, the last the last one's).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "core/io/video.hpp"
#include "tests/ui/context_fixture.hpp"
#include "tests/ui/test_scene.hpp"
#include "ui/imgui_layer.hpp"
#include "ui/panels/panels.hpp"
#include "ui/scene/camera_path.hpp"
#include "ui/scene/flythrough_job.hpp"
#include "ui/studio.hpp"
#include "ui/studio_export.hpp"
#include "ui/views/viewport.hpp"
#include <imgui.h>

namespace prism3d::ui::test {
namespace {
namespace fs = std::filesystem;

render::Camera view_from(double yaw, double x, double fy, int w = 320, int h = 240) {
  render::Camera c;
  c.width = w;
  c.height = h;
  c.fx = c.fy = fy;
  c.cx = 0.5 * w;
  c.cy = 0.5 * h;
  c.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  c.t = -c.R * Eigen::Vector3d(x, 0, 0);
  return c;
}

double pose_gap(const render::Camera& a, const render::Camera& b) { return (a.R - b.R).norm() + (a.t - b.t).norm(); }

TEST(StudioCameraPath, KeyFromCameraRoundTrips) {
  const render::Camera c = view_from(0.3, 0.5, 200);
  const render::Camera back = camera_from_key(key_from_camera(c), 320, 240);
  EXPECT_LT(pose_gap(c, back), 1e-12);
  EXPECT_NEAR(back.fy, 200, 1e-9);
  // Another size keeps the vertical field of view.
  EXPECT_NEAR(camera_from_key(key_from_camera(c), 640, 480).fy, 400, 1e-9);
}

TEST(StudioCameraPath, KeyframesGiveASmoothPathThroughThem) {
  CameraPath path;
  EXPECT_EQ(path.frame_count(50), 0);
  path.add_keyframe(view_from(-0.2, -1, 200));
  EXPECT_EQ(path.frame_count(50), 0);  // one keyframe is no path
  path.add_keyframe(view_from(0.0, 0, 250));
  path.add_keyframe(view_from(0.2, 1, 300));
  ASSERT_EQ(path.frame_count(50), 50);
  const std::vector<render::Camera> cams = path.cameras(50, 160, 120);
  ASSERT_EQ(cams.size(), 50u);
  EXPECT_LT(pose_gap(cams.front(), view_from(-0.2, -1, 200)), 1e-9);
  EXPECT_LT(pose_gap(cams.back(), view_from(0.2, 1, 300)), 1e-9);
  EXPECT_NEAR(cams.front().fy, 100, 1e-9);  // 200 at 240 px high is 100 at 120
  EXPECT_NEAR(cams.back().fy, 150, 1e-9);
  // Smooth: no step is much longer than the mean step, and the centres move monotonically in x.
  double total = 0, longest = 0;
  for (size_t f = 1; f < cams.size(); ++f) {
    const double step = (cams[f].center() - cams[f - 1].center()).norm();
    total += step;
    longest = std::max(longest, step);
    EXPECT_GT(cams[f].center().x(), cams[f - 1].center().x());
    EXPECT_EQ(cams[f].width, 160);
  }
  EXPECT_LT(longest, 1.5 * total / (cams.size() - 1));
}

TEST(StudioCameraPath, RecordingSamplesAtTheFrameRate) {
  CameraPath path;
  path.add_keyframe(view_from(0, 0, 200));
  path.start_recording(10.0, 10);  // replaces the keyframes
  EXPECT_TRUE(path.keys().empty());
  path.sample(view_from(0.0, 0.0, 200), 10.0);   // frame 0
  path.sample(view_from(0.1, 0.1, 200), 10.05);  // too early
  path.sample(view_from(0.2, 0.2, 200), 10.1);   // frame 1
  path.sample(view_from(0.3, 0.3, 200), 10.35);  // frames 2 and 3 (one was missed)
  path.stop_recording();
  path.sample(view_from(0.4, 0.4, 200), 11.0);  // stopped: ignored
  ASSERT_EQ(path.kind(), CameraPath::Kind::kRecording);
  ASSERT_EQ(path.frame_count(999), 4);
  const std::vector<render::Camera> cams = path.cameras(999, 320, 240);
  ASSERT_EQ(cams.size(), 4u);
  EXPECT_LT(pose_gap(cams[0], view_from(0.0, 0.0, 200)), 1e-12);
  EXPECT_LT(pose_gap(cams[1], view_from(0.2, 0.2, 200)), 1e-12);
  EXPECT_LT(pose_gap(cams[2], view_from(0.3, 0.3, 200)), 1e-12);
  EXPECT_LT(pose_gap(cams[3], view_from(0.3, 0.3, 200)), 1e-12);
  // A keyframe after a recording starts a keyframe path.
  path.add_keyframe(view_from(0, 0, 200));
  EXPECT_EQ(path.kind(), CameraPath::Kind::kKeyframes);
  EXPECT_EQ(path.keys().size(), 1u);
}

cv::Mat video_frame(const fs::path& file, int index) {
  cv::VideoCapture cap(file.string(), cv::CAP_FFMPEG);
  cv::Mat f;
  for (int k = 0; k <= index; ++k)
    if (!cap.read(f)) return {};
  return f.clone();
}

cv::Mat as_bgr(const io::Image& img) {
  cv::Mat m(img.height, img.width, CV_32FC3, const_cast<float*>(img.data.data()));
  cv::Mat out;
  m.convertTo(out, CV_8UC3, 255.0);
  cv::cvtColor(out, out, cv::COLOR_RGB2BGR);
  return out;
}

double mean_abs(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_L1) / double(a.total() * 3); }

TEST(FlythroughJob, WritesTheKeyframePathAsAVideo) {
  const fs::path dir = fs::temp_directory_path() / ("prism3d_path_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  train::Snapshot snap;
  snap.gaussians = std::make_shared<const render::Gaussians>(make_scene(400, 3));
  snap.sh_degree = 3;
  StudioState state;
  state.video_path = (dir / "path.mp4").string();
  state.video_width = 161;  // rounded down to 160 for the video
  state.video_height = 120;
  state.path_frames = 12;
  FlythroughJob job;
  EXPECT_THROW(start_flythrough_video(snap, state, job), Error);  // no path yet
  const render::Camera a = view_from(-0.25, -0.8, 200), b = view_from(0.25, 0.8, 200);
  state.camera_path.add_keyframe(a);
  state.camera_path.add_keyframe(b);
  start_flythrough_video(snap, state, job);
  job.wait();
  ASSERT_FALSE(job.running());
  EXPECT_NE(job.message().find("wrote 12 frames"), std::string::npos) << job.message();
  const io::VideoInfo info = io::read_video_info(dir / "path.mp4");
  EXPECT_EQ(info.frames, 12);
  EXPECT_EQ(info.width, 160);
  EXPECT_EQ(info.height, 120);
  // The first frame is the first keyframe's view and the last the last one's (codec noise aside).
  const cv::Mat first = video_frame(dir / "path.mp4", 0), last = video_frame(dir / "path.mp4", 11);
  ASSERT_FALSE(first.empty());
  ASSERT_FALSE(last.empty());
  const cv::Mat ra = as_bgr(render_sharp_view(*snap.gaussians, 3, camera_from_key(key_from_camera(a), 160, 120)));
  const cv::Mat rb = as_bgr(render_sharp_view(*snap.gaussians, 3, camera_from_key(key_from_camera(b), 160, 120)));
  ASSERT_GT(mean_abs(ra, rb), 10.0);  // the two views differ enough to tell apart
  EXPECT_LT(mean_abs(first, ra), 0.3 * mean_abs(first, rb));
  EXPECT_LT(mean_abs(last, rb), 0.3 * mean_abs(last, ra));
  fs::remove_all(dir);
}

TEST(FlythroughJob, CancelLeavesNoVideo) {
  const fs::path dir = fs::temp_directory_path() / ("prism3d_cancel_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto g = std::make_shared<const render::Gaussians>(make_scene(2000, 5));
  std::vector<render::Camera> cams(2000, view_from(0, 0, 400, 640, 480));
  FlythroughJob job;
  job.start(g, cams, dir / "long.mp4", {});
  while (job.frames_done() < 2 && job.running()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  job.cancel();
  job.wait();
  EXPECT_NE(job.message().find("cancelled"), std::string::npos) << job.message();
  EXPECT_FALSE(fs::exists(dir / "long.mp4"));
  EXPECT_LT(job.frames_done(), 2000);
  fs::remove_all(dir);
}

// The studio samples the viewport into a recording on every frame, whichever panel is open.
class StudioRecordingTest : public BackendTest {};

TEST_P(StudioRecordingTest, TheStudioRecordsItsViewport) {
  auto source = make_static_source(make_scene(300, 7), 3, "seeded", {}, {});
  ImGuiLayer layer;
  Studio studio(source);
  studio.state().camera_path.start_recording(studio_clock_s(), 50);
  const auto t0 = std::chrono::steady_clock::now();
  for (int f = 0; f < 6; ++f) {
    ImGuiLayer::set_headless_input(640, 400);
    layer.begin_frame();
    studio.frame();
    layer.end_frame(640, 400);
    if (f == 2) studio.viewport().nav().orbit(200, 0);  // the user turns the view mid-recording
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  studio.state().camera_path.stop_recording();
  const auto& keys = studio.state().camera_path.keys();
  // 50 fps over the frames drawn (the last frame's sample is the last one taken).
  EXPECT_GE(int(keys.size()), int(0.7 * 50 * (seconds - 0.04)));
  EXPECT_LE(int(keys.size()), int(50 * seconds) + 1);
  ASSERT_GE(keys.size(), 2u);
  EXPECT_GT((keys.front().T_wc - keys.back().T_wc).norm(), 1e-3);  // the turn is in the recording
}

// The Video section draws in each of its states (empty, keyframes, recording, rendering, done)
// and leaves ImGui balanced; its controls are where the state log says.
TEST_P(StudioRecordingTest, VideoPanelDrawsInEveryState) {
  auto source = make_static_source(make_scene(300, 7), 3, "seeded", {}, {});
  const auto snap = source->snapshot();
  ImGuiLayer layer;
  StudioState state;
  Viewport viewport;
  FlythroughJob job;
  const fs::path dir = fs::temp_directory_path() / ("prism3d_panel_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  state.video_path = (dir / "v.mp4").string();
  state.video_width = 64, state.video_height = 48, state.path_frames = 4;
  auto frame = [&] {
    ImGuiLayer::set_headless_input(640, 400);
    layer.begin_frame();
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(400, 400));
    ImGui::Begin("Video");
    draw_video_panel(*snap, state, viewport, job);
    ImGui::End();
    layer.end_frame(640, 400);
  };
  frame();
  EXPECT_GT(state.widget_rects["path_keyframe"].w, 0);
  EXPECT_GT(state.widget_rects["path_render"].w, 0);
  state.camera_path.add_keyframe(view_from(-0.2, -0.5, 200));
  state.camera_path.add_keyframe(view_from(0.2, 0.5, 200));
  frame();
  start_flythrough_video(*snap, state, job);
  frame();  // possibly while it renders
  job.wait();
  frame();
  EXPECT_EQ(io::read_video_info(dir / "v.mp4").frames, 4);
  state.camera_path.start_recording(studio_clock_s(), 24);
  frame();
  state.camera_path.stop_recording();
  frame();
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Backends, StudioRecordingTest, ::testing::Values(app::Backend::kEgl, app::Backend::kOsmesa),
                         backend_name);

}  // namespace
}  // namespace prism3d::ui::test
