#include "ui/studio_export.hpp"

#include <algorithm>
#include <sstream>

#include "core/common/error.hpp"
#include "core/io/tum.hpp"
#include "core/render/gaussian_rows.hpp"
#include "ui/headless.hpp"
#include "ui/render/projection.hpp"
#include "ui/scene/exposure_pose.hpp"
#include "core/render/rasterizer_factory.hpp"

namespace prism3d::ui {
namespace fs = std::filesystem;

render::Gaussians apply_crop(const render::Gaussians& g, const CropBox& box) {
  if (!box.enabled) return g;
  std::vector<size_t> keep;
  for (size_t i = 0; i < g.size(); ++i) {
    const float* m = &g.means[3 * i];
    if (m[0] >= box.min.x() && m[1] >= box.min.y() && m[2] >= box.min.z() && m[0] <= box.max.x() &&
        m[1] <= box.max.y() && m[2] <= box.max.z())
      keep.push_back(i);
  }
  return render::select_gaussian_rows(g, keep);
}

io::Image render_sharp_view(const render::Gaussians& g, int sh_degree, const render::Camera& cam) {
  const std::unique_ptr<render::Rasterizer> cpu = render::make_rasterizer(render::Backend::kCpu, 0);
  render::RenderOptions opt;
  opt.sh_degree = sh_degree;
  render::Render r = cpu->forward(g, cam, opt);
  io::Image img;
  img.width = r.width;
  img.height = r.height;
  img.data = std::move(r.color);
  return img;
}

std::string trajectories_tum(const train::Snapshot& snap) {
  std::ostringstream out;
  out << "# PRISM3D exposure trajectories (studio export, iteration " << snap.iteration
      << "): t = image_index + u, camera-to-world, OpenCV axes\n";
  for (size_t k = 0; k < snap.trajectories.size(); ++k) {
    const auto& tr = snap.trajectories[k];
    out << "# " << k << " " << tr.name << "\n";
    const size_t n = tr.virtual_poses.size();
    for (size_t j = 0; j < n; ++j)
      out << io::tum_line(double(k) + (n > 1 ? double(j) / double(n - 1) : 0.5), tr.virtual_poses[j]);
  }
  return out.str();
}

int export_deblurred(const train::Snapshot& snap, const CropBox& crop, const fs::path& dir) {
  if (!snap.gaussians) throw Error(dir.string() + ": nothing to export yet (the trainer has published no Gaussians)");
  if (snap.intrinsics.width <= 0 || snap.trajectories.empty())
    throw Error(dir.string() + ": this scene has no training views to deblur");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw Error(dir.string() + ": cannot create the folder (" + ec.message() + ")");
  const render::Gaussians g = apply_crop(*snap.gaussians, crop);
  int n = 0;
  for (const auto& tr : snap.trajectories) {
    const render::Camera cam = camera_from_pose(pose_at(tr, 0.5), snap.intrinsics);
    io::write_image(dir / fs::path(tr.name).filename().replace_extension(".png"),
                    render_sharp_view(g, snap.sh_degree, cam));
    ++n;
  }
  return n;
}

void start_flythrough_video(const train::Snapshot& snap, const StudioState& state, FlythroughJob& job) {
  const fs::path out = state.video_path;
  if (!snap.gaussians) throw Error(out.string() + ": nothing to render yet (the trainer has published no Gaussians)");
  int w = state.video_width, h = state.video_height;
  if (io::is_video_file(out)) w &= ~1, h &= ~1;
  if (w < 2 || h < 2) throw Error(out.string() + ": the video size is too small");
  std::vector<render::Camera> cams = state.camera_path.cameras(state.path_frames, w, h);
  if (cams.empty())
    throw Error(out.string() + ": the camera path is empty (add two keyframes, or record the viewport)");
  auto g = state.crop.enabled ? std::make_shared<const render::Gaussians>(apply_crop(*snap.gaussians, state.crop))
                              : snap.gaussians;
  io::FlythroughRenderOptions opt;
  opt.sh_degree = snap.sh_degree;
  opt.fps = state.video_fps;
  job.start(std::move(g), std::move(cams), out, opt);
}

}  // namespace prism3d::ui
