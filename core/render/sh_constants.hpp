#pragma once
// Real spherical-harmonics normalisation constants (degrees 0-3, the 3DGS convention). Plain
// constants with no library types, so the SIMD kernels compiled under a target pragma can use
// the same values as splat_math.hpp.
namespace prism3d::render::splat {

inline constexpr double kC0 = 0.28209479177387814;
inline constexpr double kC1 = 0.4886025119029199;
inline constexpr double kC2[5] = {1.0925484305920792, -1.0925484305920792, 0.31539156525252005, -1.0925484305920792,
                                  0.5462742152960396};
inline constexpr double kC3[7] = {-0.5900435899266435, 2.890611442640554, -0.4570457994644658, 0.3731763325901154,
                                  -0.4570457994644658, 1.445305721320277, -0.5900435899266435};

}  // namespace prism3d::render::splat
