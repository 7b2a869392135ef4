#include "ui/gl/texture.hpp"

#include <algorithm>
#include <vector>

namespace prism3d::ui::gl {

void ImageTexture::upload(const io::Image& image) {
  if (!tex_) tex_ = make_texture();
  width_ = image.width;
  height_ = image.height;
  std::vector<unsigned char> rgba(static_cast<size_t>(width_) * height_ * 4);
  for (size_t i = 0; i < static_cast<size_t>(width_) * height_; ++i) {
    for (int c = 0; c < 3; ++c)
      rgba[i * 4 + c] = static_cast<unsigned char>(std::clamp(image.data[i * 3 + c], 0.0f, 1.0f) * 255.0f + 0.5f);
    rgba[i * 4 + 3] = 255;
  }
  glBindTexture(GL_TEXTURE_2D, tex_.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width_, height_, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

}  // namespace prism3d::ui::gl
