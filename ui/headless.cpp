#include "ui/headless.hpp"

namespace prism3d::ui {

io::Image image_from_rgba8(const std::vector<unsigned char>& rgba, int width, int height) {
  io::Image img;
  img.width = width;
  img.height = height;
  img.data.resize(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i < static_cast<size_t>(width) * height; ++i)
    for (int c = 0; c < 3; ++c) img.data[i * 3 + c] = rgba[i * 4 + c] / 255.0f;
  return img;
}

io::Image image_from_rgba_float(const std::vector<float>& rgba, int width, int height) {
  io::Image img;
  img.width = width;
  img.height = height;
  img.data.resize(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i < static_cast<size_t>(width) * height; ++i)
    for (int c = 0; c < 3; ++c) img.data[i * 3 + c] = rgba[i * 4 + c];
  return img;
}

io::Image render_gaussians(const render::Gaussians& g, const render::Camera& cam, const SplatStyle& style,
                           bool float_output) {
  SplatRenderer renderer;
  renderer.upload(g);
  gl::Framebuffer accum(gl::Framebuffer::Format::kRgba32f);
  gl::Framebuffer display(gl::Framebuffer::Format::kRgba8);
  renderer.render(cam, style, accum, display);
  glFinish();
  if (float_output && style.mode == RenderMode::kColor)
    return image_from_rgba_float(accum.read_rgba_float(), cam.width, cam.height);
  return image_from_rgba8(display.read_rgba8(), cam.width, cam.height);
}

}  // namespace prism3d::ui
