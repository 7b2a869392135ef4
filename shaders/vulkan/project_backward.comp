#version 460
// Projection backward: per Gaussian, splat::projection_backward (core/render/splat_math.hpp) in
// float on its summed screen gradient: the parameter gradients (written whole, zero where the
// Gaussian had none), its pose gradient (left perturbation V <- Exp(delta) V, delta = (rho, phi):
// mean, covariance and SH view-direction paths) and its screen statistics.
#include "common.glsl"

layout(local_size_x = 256) in;

layout(push_constant, std430) uniform Push {
  Floats params;
  Floats gauss;
  Floats screen_grads;  // [N][kScreenGradFloats]
  Floats grads;         // packed like gauss
  Floats pose;          // [N][6]
  Floats stats;         // [N][2]: radius (0: not visible), |dL/d mean2d|
  Floats unused6, unused7, unused8, unused9;
  uint n, width, height, sh_degree, tiles_x, tiles_y, u0, u1;
} pc;

#include "projection.glsl"

void write_zero(uint i) {
  const uint n = pc.n;
  for (uint k = 0u; k < 3u; ++k) {
    pc.grads.v[off_means(n) + 3u * i + k] = 0.0;
    pc.grads.v[off_scales(n) + 3u * i + k] = 0.0;
    pc.grads.v[off_sh0(n) + 3u * i + k] = 0.0;
  }
  for (uint k = 0u; k < 4u; ++k) pc.grads.v[off_quats(n) + 4u * i + k] = 0.0;
  pc.grads.v[off_opacity(n) + i] = 0.0;
  for (uint k = 0u; k < 45u; ++k) pc.grads.v[off_rest(n) + 45u * i + k] = 0.0;
  for (uint k = 0u; k < 6u; ++k) pc.pose.v[6u * i + k] = 0.0;
}

void main() {
  const uint i = global_index();
  if (i >= pc.n) return;
  const uint n = pc.n;
  write_zero(i);
  pc.stats.v[2u * i] = 0.0;
  pc.stats.v[2u * i + 1u] = 0.0;
  const Projection pr = project(i);
  if (!pr.visible) return;
  pc.stats.v[2u * i] = pr.radius;
  float sg[10];
  bool any = false;
  for (uint k = 0u; k < 10u; ++k) {
    sg[k] = pc.screen_grads.v[kScreenGradFloats * i + k];
    any = any || sg[k] != 0.0;
  }
  if (!any) return;
  pc.stats.v[2u * i + 1u] = length(vec2(sg[0], sg[1]));
  const int degree = int(pc.sh_degree);
  const mat3 R = cam_R();

  // Colour -> SH coefficients and view direction.
  float dn;
  const vec3 d = view_dir(i, dn);
  const vec3 raw = sh_color_raw(i, degree);
  vec3 gcol = vec3(raw.x > 0.0 ? sg[6] : 0.0, raw.y > 0.0 ? sg[7] : 0.0, raw.z > 0.0 ? sg[8] : 0.0);
  float y[16];
  vec3 dy[16];
  sh_basis(degree, d, y);
  sh_basis_grad(degree, d, dy);
  for (uint ch = 0u; ch < 3u; ++ch) pc.grads.v[off_sh0(n) + 3u * i + ch] = y[0] * gcol[ch];
  vec3 g_d = vec3(0);
  for (int k = 1; k < sh_coeffs(degree); ++k) {
    float dt = 0.0;
    for (int ch = 0; ch < 3; ++ch) {
      pc.grads.v[off_rest(n) + 45u * i + uint(3 * (k - 1) + ch)] = y[k] * gcol[ch];
      dt += sh_rest(i, k, ch) * gcol[ch];
    }
    g_d += dt * dy[k];
  }
  vec3 g_dir = vec3(0);
  if (dn > 0.0) g_dir = (g_d - dot(g_d, d) * d) / dn;

  // Conic -> 2-D covariance -> camera covariance and Jacobian (GLSL: M[column][row]).
  const mat2 Q = mat2(pr.conic.x, pr.conic.y, pr.conic.y, pr.conic.z);
  const mat2 GQ = mat2(sg[2], 0.5 * sg[3], 0.5 * sg[3], sg[4]);
  const mat2 G2 = -Q * GQ * Q;
  const mat3x2 J = mat3x2(pr.j00, 0.0, 0.0, pr.j11, pr.j02, pr.j12);  // 2 rows, 3 columns
  const mat3 Gc = transpose(J) * G2 * J;
  const mat3x2 GJ = 2.0 * G2 * J * pr.cov_cam;

  const float px = pr.p.x, py = pr.p.y, z = pr.p.z;
  const float fx = pc.params.v[P_FX], fy = pc.params.v[P_FY];
  vec3 gp = vec3(fx / z * sg[0], fy / z * sg[1], -(fx * px * sg[0] + fy * py * sg[1]) / (z * z));
  const float z2 = z * z, z3 = z2 * z;
  if (!pr.clamp_x)
    gp.x += -fx / z2 * GJ[2][0];
  else
    gp.z += -fx * pr.tx / z3 * GJ[2][0];
  if (!pr.clamp_y)
    gp.y += -fy / z2 * GJ[2][1];
  else
    gp.z += -fy * pr.ty / z3 * GJ[2][1];
  gp.z += -fx / z2 * GJ[0][0] - fy / z2 * GJ[1][1] + 2.0 * fx * pr.tx / z3 * GJ[2][0] + 2.0 * fy * pr.ty / z3 * GJ[2][1];
  gp.z += sg[9];

  // World-space mean and covariance.
  const vec3 g_mu = transpose(R) * gp + g_dir;
  const mat3 Gw = transpose(R) * Gc * R;
  const mat3 S = mat3(pr.scale.x, 0, 0, 0, pr.scale.y, 0, 0, 0, pr.scale.z);
  const mat3 gM = (Gw + transpose(Gw)) * (pr.rot * S);
  const mat3 gR = gM * S;
  for (uint k = 0u; k < 3u; ++k) {
    pc.grads.v[off_means(n) + 3u * i + k] = g_mu[k];
    pc.grads.v[off_scales(n) + 3u * i + k] = dot(pr.rot[k], gM[k]) * pr.scale[k];
  }
  vec4 qv = g_quat(i);
  const float qn = sqrt(dot(qv, qv));
  qv /= qn;
  const float qw = qv.x, qx = qv.y, qy = qv.z, qz = qv.w;
#define G(r, c) gR[c][r]
  vec4 vq;
  vq.x = 2.0 * (qx * (G(2, 1) - G(1, 2)) + qy * (G(0, 2) - G(2, 0)) + qz * (G(1, 0) - G(0, 1)));
  vq.y = 2.0 * (-2.0 * qx * (G(1, 1) + G(2, 2)) + qy * (G(1, 0) + G(0, 1)) + qz * (G(2, 0) + G(0, 2)) +
                qw * (G(2, 1) - G(1, 2)));
  vq.z = 2.0 * (qx * (G(1, 0) + G(0, 1)) - 2.0 * qy * (G(0, 0) + G(2, 2)) + qz * (G(2, 1) + G(1, 2)) +
                qw * (G(0, 2) - G(2, 0)));
  vq.w = 2.0 * (qx * (G(2, 0) + G(0, 2)) + qy * (G(2, 1) + G(1, 2)) - 2.0 * qz * (G(0, 0) + G(1, 1)) +
                qw * (G(1, 0) - G(0, 1)));
#undef G
  const vec4 gq = (vq - dot(vq, qv) * qv) / qn;
  for (uint k = 0u; k < 4u; ++k) pc.grads.v[off_quats(n) + 4u * i + k] = gq[k];
  pc.grads.v[off_opacity(n) + i] = sg[5] * pr.opacity * (1.0 - pr.opacity);

  // Pose: rho = dL/dp + R dL/ddir; phi = p x dL/dp + vee(B - B^T), B = Gc Sc - Sc Gc.
  const vec3 rho = gp + R * g_dir;
  const mat3 B = Gc * pr.cov_cam - pr.cov_cam * Gc;
  const mat3 A = B - transpose(B);
  const vec3 phi = cross(pr.p, gp) + vec3(A[1][2], A[2][0], A[0][1]);
  for (uint k = 0u; k < 3u; ++k) {
    pc.pose.v[6u * i + k] = rho[k];
    pc.pose.v[6u * i + 3u + k] = phi[k];
  }
}
