#include "core/io/colour.hpp"

#include <algorithm>
#include <cmath>

namespace prism3d::io {

float srgb_to_linear(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

Image to_linear(const Image& srgb) {
  Image out = srgb;
  for (float& v : out.data) v = srgb_to_linear(v);
  return out;
}

Image to_srgb(const Image& linear) {
  Image out = linear;
  for (float& v : out.data) v = linear_to_srgb(v);
  return out;
}

}  // namespace prism3d::io
