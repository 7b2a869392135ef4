#include "core/synth/colour.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"

namespace prism3d::synth {

io::Image mean_image(const std::vector<const io::Image*>& images) {
  if (images.empty()) throw Error("mean_image: no images to average");
  io::Image out;
  out.width = images[0]->width;
  out.height = images[0]->height;
  std::vector<double> acc(images[0]->data.size(), 0.0);
  for (const io::Image* im : images) {
    if (im->width != out.width || im->height != out.height || im->data.size() != acc.size())
      throw Error("mean_image: images differ in size");
    for (size_t i = 0; i < acc.size(); ++i) acc[i] += im->data[i];
  }
  out.data.resize(acc.size());
  const double inv = 1.0 / images.size();
  for (size_t i = 0; i < acc.size(); ++i) out.data[i] = static_cast<float>(acc[i] * inv);
  return out;
}

io::Image downsample_box(const io::Image& image, int factor) {
  if (factor == 1) return image;
  if (factor < 1 || image.width % factor || image.height % factor)
    throw Error("downsample_box: size is not a multiple of the factor");
  io::Image out;
  out.width = image.width / factor;
  out.height = image.height / factor;
  out.data.assign(static_cast<size_t>(out.width) * out.height * 3, 0.0f);
  const float inv = 1.0f / (factor * factor);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      float* o = out.pixel(x, y);
      for (int dy = 0; dy < factor; ++dy)
        for (int dx = 0; dx < factor; ++dx) {
          const float* p = image.pixel(x * factor + dx, y * factor + dy);
          o[0] += p[0];
          o[1] += p[1];
          o[2] += p[2];
        }
      o[0] *= inv;
      o[1] *= inv;
      o[2] *= inv;
    }
  return out;
}

}  // namespace prism3d::synth
