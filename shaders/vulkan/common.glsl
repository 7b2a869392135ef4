// Shared declarations of the Vulkan compute stages (core/render/vulkan/). Every buffer is reached
// through its device address in the push constants: 10 buffer references, then 8 uints
// (vulkan_stages.hpp's StagePush has the same layout).
//
// The frame's parameter buffer (params, floats): R[9] (world -> camera, row-major), t[3],
// centre[3], fx, fy, cx, cy, FoV limits xp xn yp yn, near, far, eps2d, lambda floor, bg[3].
// The Gaussians (gauss, floats) are packed as [means 3N | quats 4N | log_scales 3N |
// opacity_logits N | sh0 3N | sh_rest 45N], the gradients likewise.
#extension GL_EXT_buffer_reference : require

layout(buffer_reference, std430, buffer_reference_align = 4) buffer Floats { float v[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) buffer Uints { uint v[]; };

const int P_R = 0, P_T = 9, P_CENTER = 12, P_FX = 15, P_FY = 16, P_CX = 17, P_CY = 18;
const int P_LIM_XP = 19, P_LIM_XN = 20, P_LIM_YP = 21, P_LIM_YN = 22;
const int P_NEAR = 23, P_FAR = 24, P_EPS2D = 25, P_LAMBDA_FLOOR = 26, P_BG = 27;

const uint kTile = 16u;
const float kMaxAlpha = 0.99;
const float kMinAlpha = 1.0 / 255.0;
const float kTransmittanceStop = 1e-4;
const float kMinDepthAlpha = 1e-10;

// The index of a 1-D stage's invocation: its dispatches are 2-D when the groups exceed one row.
uint global_index() { return gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x + gl_GlobalInvocationID.x; }

// Offsets of the packed Gaussian (and gradient) arrays for n Gaussians.
uint off_means(uint n) { return 0u; }
uint off_quats(uint n) { return 3u * n; }
uint off_scales(uint n) { return 7u * n; }
uint off_opacity(uint n) { return 10u * n; }
uint off_sh0(uint n) { return 11u * n; }
uint off_rest(uint n) { return 14u * n; }

// One projected splat as the rasterization stages read it (floats per Gaussian).
const uint kSplatFloats = 12u;  // mx my a b c opacity r g b z radius (0: not visible) positive-mask
// Screen-space gradient of one Gaussian (the CPU backend's slot layout).
const uint kScreenGradFloats = 10u;  // mean2d xy, conic abc, opacity, colour rgb, depth
