#pragma once
// The studio's camera path for a fly-through video of the current scene: keyframes the user adds
// from the viewport (a smooth path through them, math::interpolate_poses), or a recording of the
// viewport while the user navigates (one pose every 1/fps seconds, replayed in real time).
#include <Eigen/Core>
#include <vector>

#include "core/render/camera.hpp"

namespace prism3d::ui {

class CameraPath {
 public:
  enum class Kind { kKeyframes, kRecording };
  struct Key {
    Eigen::Matrix4d T_wc = Eigen::Matrix4d::Identity();  // camera-to-world, OpenCV axes
    double vertical_fov_deg = 50;
  };

  // Adds the viewport camera as the next keyframe (a recording made before is dropped).
  void add_keyframe(const render::Camera& cam);
  // Recording: the viewport camera is sampled by sample() from now on, replacing the path.
  void start_recording(double now_s, double fps);
  void stop_recording() { recording_ = false; }
  // While recording: appends cam when 1/fps seconds of now_s have passed since the last sample
  // (as many copies as frames were missed, so a stop of the user's stays a stop in the video).
  void sample(const render::Camera& cam, double now_s);
  void clear();

  bool recording() const { return recording_; }
  Kind kind() const { return kind_; }
  const std::vector<Key>& keys() const { return keys_; }
  // Video frames the path gives: a recording its samples; keyframes the `frames` asked for
  // (0 with fewer than two keyframes).
  int frame_count(int frames) const;
  // The video's cameras at width x height: square pixels, centred principal point, the field of
  // view interpolated between keyframes.
  std::vector<render::Camera> cameras(int frames, int width, int height) const;

 private:
  Kind kind_ = Kind::kKeyframes;
  std::vector<Key> keys_;
  bool recording_ = false;
  double fps_ = 24, next_sample_s_ = 0;
};

// The pose and vertical field of view of a viewport camera.
CameraPath::Key key_from_camera(const render::Camera& cam);
// A camera at width x height looking from key.
render::Camera camera_from_key(const CameraPath::Key& key, int width, int height);

}  // namespace prism3d::ui
