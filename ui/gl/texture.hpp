#pragma once
// A 2-D RGBA8 texture for displaying images (strip, heatmaps) through ImGui::Image.
#include "core/io/image.hpp"
#include "ui/gl/handle.hpp"

namespace prism3d::ui::gl {

class ImageTexture {
 public:
  void upload(const io::Image& image);  // float RGB [0,1] -> RGBA8
  GLuint id() const { return tex_.id(); }
  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return !tex_; }

 private:
  TextureHandle tex_;
  int width_ = 0, height_ = 0;
};

}  // namespace prism3d::ui::gl
