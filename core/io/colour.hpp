#pragma once
// sRGB <-> linear light (IEC 61966-2-1), the one transfer function the project uses: synth blurs
// and simulates events in linear light, EDI deblurs in linear light.
#include "core/io/image.hpp"

namespace prism3d::io {

float srgb_to_linear(float c);  // input clamped to [0,1]
float linear_to_srgb(float c);  // input clamped to [0,1]
Image to_linear(const Image& srgb);
Image to_srgb(const Image& linear);

}  // namespace prism3d::io
