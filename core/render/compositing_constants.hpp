#pragma once
// The compositing rule's constants (docs/method.md#rasterizer), shared by the reference, the
// fast CPU kernels and the shaders' host code. Values only: the ISA-specific kernel files
// include this without pulling in any inline function.
namespace prism3d::render::splat {

inline constexpr double kMaxAlpha = 0.99;
inline constexpr double kMinAlpha = 1.0 / 255.0;
inline constexpr double kTransmittanceStop = 1e-4;
inline constexpr double kMinDepthAlpha = 1e-10;
inline constexpr int kTile = 16;

}  // namespace prism3d::render::splat
