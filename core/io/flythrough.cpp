#include "core/io/flythrough.hpp"

#include <cstdio>

#include "core/common/error.hpp"

namespace prism3d::io {
namespace fs = std::filesystem;

VideoResult write_flythrough(const render::Gaussians& g, const std::vector<render::Camera>& cameras,
                             const fs::path& out, const FlythroughRenderOptions& o,
                             const std::function<void(int)>& on_frame, const std::atomic<bool>* cancel) {
  if (cameras.empty()) throw Error(out.string() + ": the camera path has no frames");
  const int w = cameras.front().width, h = cameras.front().height;
  for (const auto& c : cameras)
    if (c.width != w || c.height != h) throw Error(out.string() + ": the path's cameras differ in size");
  auto rast = render::make_rasterizer(o.backend, o.threads);
  render::RenderOptions ropt;
  ropt.sh_degree = o.sh_degree;
  size_t next = 0;
  auto frame = [&](Image& img) {
    if (next >= cameras.size()) return false;
    if (cancel && cancel->load()) throw Error(out.string() + ": cancelled");
    render::Render r = rast->forward(g, cameras[next], ropt);
    img.width = r.width;
    img.height = r.height;
    img.data = std::move(r.color);
    ++next;
    if (on_frame) on_frame(int(next));
    return true;
  };
  if (is_video_file(out)) {
    if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
    return write_video(out, w, h, o.fps, frame);
  }
  // A folder: the PNG sequence, named as write_video's fallback names it.
  fs::create_directories(out);
  VideoResult res;
  res.frames_dir = out;
  res.width = w, res.height = h;
  Image img;
  while (frame(img)) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05d.png", res.frames++);
    write_image(out / name, img);
  }
  return res;
}

}  // namespace prism3d::io
