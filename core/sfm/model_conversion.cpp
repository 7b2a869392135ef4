#include "core/sfm/model_conversion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "core/math/so3.hpp"
#include "core/sfm/geometry.hpp"

namespace prism3d::sfm {
namespace {

std::array<std::uint8_t, 3> track_colour(const SfmTrack& track, const SfmState& state, const WorkingImages& w) {
  double sum[3] = {0, 0, 0};
  int n = 0;
  for (const auto& o : track.obs) {
    if (!o.inlier || !state.poses[o.image].registered) continue;
    const cv::Mat& img = w.colour[o.image];
    const int x = std::clamp(static_cast<int>(o.xy.x()), 0, img.cols - 1);
    const int y = std::clamp(static_cast<int>(o.xy.y()), 0, img.rows - 1);
    const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
    for (int k = 0; k < 3; ++k) sum[k] += c[k];
    ++n;
  }
  std::array<std::uint8_t, 3> rgb{0, 0, 0};
  for (int k = 0; k < 3 && n; ++k) rgb[k] = static_cast<std::uint8_t>(std::lround(sum[k] / n));
  return rgb;
}

}  // namespace

io::ColmapModel to_colmap(const SfmState& state, const WorkingImages& w, const std::vector<std::string>& names,
                          int full_w, int full_h, math::CameraModel model) {
  io::ColmapModel out;
  math::CameraIntrinsics cam;
  cam.camera_id = 1;
  cam.width = static_cast<std::uint64_t>(full_w);
  cam.height = static_cast<std::uint64_t>(full_h);
  if (model == math::CameraModel::kSimpleRadial) {
    cam.model = model;
    cam.params = {state.camera.f * 0.5 * (w.sx + w.sy), full_w / 2.0, full_h / 2.0, state.camera.k1};
  } else {
    cam.model = math::CameraModel::kPinhole;
    cam.params = {state.camera.f * w.sx, state.camera.f * w.sy, full_w / 2.0, full_h / 2.0};
  }
  out.cameras[1] = cam;
  for (size_t i = 0; i < state.poses.size(); ++i) {
    if (!state.poses[i].registered) continue;
    io::ColmapImage img;
    img.image_id = static_cast<std::uint32_t>(i + 1);
    img.camera_id = 1;
    img.name = names[i];
    img.qvec = math::rotation_to_quaternion<double>(pose_rotation(state.poses[i]));
    img.tvec = state.poses[i].translation;
    out.images[img.image_id] = std::move(img);
  }
  std::uint64_t next_id = 1;
  for (const auto& track : state.tracks) {
    if (!track.has_point) continue;
    io::ColmapPoint3D p;
    p.point3d_id = next_id++;
    p.xyz = track.xyz;
    p.rgb = track_colour(track, state, w);
    double err = 0;
    for (const auto& o : track.obs) {
      if (!o.inlier || !state.poses[o.image].registered) continue;
      io::ColmapImage& img = out.images.at(static_cast<std::uint32_t>(o.image + 1));
      p.track.push_back({img.image_id, static_cast<std::uint32_t>(img.xys.size())});
      img.xys.emplace_back(o.xy.x() * w.sx, o.xy.y() * w.sy);
      img.point3d_ids.push_back(static_cast<std::int64_t>(p.point3d_id));
      err += reprojection_error(state, track, o) * 0.5 * (w.sx + w.sy);
    }
    p.error = p.track.empty() ? 0 : err / p.track.size();
    out.points[p.point3d_id] = std::move(p);
  }
  return out;
}

void fill_model_stats(InitResult& r) {
  r.stats.registered_images = static_cast<int>(r.model.images.size());
  r.stats.points = r.model.points.size();
  double sum = 0;
  size_t n = 0;
  for (const auto& [id, p] : r.model.points) {
    sum += p.error * p.track.size();
    n += p.track.size();
  }
  r.stats.mean_reprojection_error_px = n ? sum / n : 0;
  if (!r.model.cameras.empty()) r.stats.focal_px = r.model.cameras.begin()->second.params.at(0);
}

}  // namespace prism3d::sfm
