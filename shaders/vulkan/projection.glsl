// Projection and spherical harmonics of one Gaussian: splat::project and splat::sh_color_raw
// (core/render/splat_math.hpp) in float. Needs common.glsl and a push block `pc` with `params`,
// `gauss`, `n`, `width`, `height`, `sh_degree`.

struct Projection {
  bool visible;
  vec3 p;         // camera-space mean
  mat3 rot;       // world rotation of the Gaussian
  vec3 scale;
  mat3 cov_cam;   // Sigma_c
  float j00, j02, j11, j12;  // perspective Jacobian (FoV clamped)
  bool clamp_x, clamp_y;
  float tx, ty;
  vec3 conic;     // a b c
  vec3 cov2d;     // xx xy yy (eps2d added)
  vec2 mean2d;
  float opacity;
  float radius;
  ivec4 rect;     // tile rectangle [x0, x1) x [y0, y1)
};

float prm(int k) { return pc.params.v[k]; }

// Eigen's R(r, c) is cam_R()[c][r].
mat3 cam_R() {
  return mat3(prm(0), prm(3), prm(6), prm(1), prm(4), prm(7), prm(2), prm(5), prm(8));
}
vec3 cam_t() { return vec3(prm(P_T), prm(P_T + 1), prm(P_T + 2)); }
vec3 cam_center() { return vec3(prm(P_CENTER), prm(P_CENTER + 1), prm(P_CENTER + 2)); }

vec3 g_mean(uint i) {
  const uint o = off_means(pc.n) + 3u * i;
  return vec3(pc.gauss.v[o], pc.gauss.v[o + 1u], pc.gauss.v[o + 2u]);
}
vec4 g_quat(uint i) {
  const uint o = off_quats(pc.n) + 4u * i;
  return vec4(pc.gauss.v[o], pc.gauss.v[o + 1u], pc.gauss.v[o + 2u], pc.gauss.v[o + 3u]);
}

mat3 quat_to_rot(float w, float x, float y, float z) {
  const vec3 r0 = vec3(1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y));
  const vec3 r1 = vec3(2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x));
  const vec3 r2 = vec3(2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y));
  return transpose(mat3(r0, r1, r2));
}

float sigmoid(float x) { return 1.0 / (1.0 + exp(-x)); }

Projection project(uint i) {
  Projection pr;
  pr.visible = false;
  const mat3 R = cam_R();
  const vec3 mu = g_mean(i);
  pr.p = R * mu + cam_t();
  const float z = pr.p.z;
  if (!(z >= prm(P_NEAR)) || z > prm(P_FAR)) return pr;
  vec4 q = g_quat(i);
  const float qn = sqrt(dot(q, q));
  if (!(qn > 0.0)) return pr;
  q /= qn;
  pr.rot = quat_to_rot(q.x, q.y, q.z, q.w);
  const uint so = off_scales(pc.n) + 3u * i;
  pr.scale = exp(vec3(pc.gauss.v[so], pc.gauss.v[so + 1u], pc.gauss.v[so + 2u]));
  const mat3 rc = R * pr.rot * mat3(pr.scale.x, 0, 0, 0, pr.scale.y, 0, 0, 0, pr.scale.z);
  pr.cov_cam = rc * transpose(rc);

  const float lim_xp = prm(P_LIM_XP), lim_xn = prm(P_LIM_XN), lim_yp = prm(P_LIM_YP), lim_yn = prm(P_LIM_YN);
  const float xz = pr.p.x / z, yz = pr.p.y / z;
  pr.clamp_x = xz < -lim_xn || xz > lim_xp;
  pr.clamp_y = yz < -lim_yn || yz > lim_yp;
  pr.tx = z * clamp(xz, -lim_xn, lim_xp);
  pr.ty = z * clamp(yz, -lim_yn, lim_yp);
  const float fx = prm(P_FX), fy = prm(P_FY);
  pr.j00 = fx / z;
  pr.j02 = -fx * pr.tx / (z * z);
  pr.j11 = fy / z;
  pr.j12 = -fy * pr.ty / (z * z);
  // jr = J rc: rows of rc are (rc[0][r], rc[1][r], rc[2][r]).
  const vec3 rc0 = vec3(rc[0][0], rc[1][0], rc[2][0]), rc1 = vec3(rc[0][1], rc[1][1], rc[2][1]);
  const vec3 rc2 = vec3(rc[0][2], rc[1][2], rc[2][2]);
  const vec3 jr0 = pr.j00 * rc0 + pr.j02 * rc2;
  const vec3 jr1 = pr.j11 * rc1 + pr.j12 * rc2;
  const float eps = prm(P_EPS2D);
  const float a = dot(jr0, jr0) + eps, b = dot(jr0, jr1), c = dot(jr1, jr1) + eps;
  pr.cov2d = vec3(a, b, c);
  const float det = a * c - b * b;
  if (!(det > 0.0)) return pr;
  pr.conic = vec3(c / det, -b / det, a / det);
  const float half_tr = 0.5 * (a + c);
  const float lambda = half_tr + sqrt(max(prm(P_LAMBDA_FLOOR), half_tr * half_tr - det));
  pr.radius = ceil(3.0 * sqrt(lambda));
  pr.mean2d = vec2(fx * xz + prm(P_CX), fy * yz + prm(P_CY));
  const float mx = pr.mean2d.x, my = pr.mean2d.y, r = pr.radius;
  const float W = float(pc.width), H = float(pc.height);
  if (!(r > 0.0) || mx + r <= 0.0 || mx - r >= W || my + r <= 0.0 || my - r >= H) return pr;
  const int tiles_x = int((pc.width + kTile - 1u) / kTile), tiles_y = int((pc.height + kTile - 1u) / kTile);
  pr.rect.x = clamp(int(floor((mx - r) / float(kTile))), 0, tiles_x);
  pr.rect.y = clamp(int(ceil((mx + r) / float(kTile))), 0, tiles_x);
  pr.rect.z = clamp(int(floor((my - r) / float(kTile))), 0, tiles_y);
  pr.rect.w = clamp(int(ceil((my + r) / float(kTile))), 0, tiles_y);
  if (pr.rect.x >= pr.rect.y || pr.rect.z >= pr.rect.w) return pr;
  pr.opacity = sigmoid(pc.gauss.v[off_opacity(pc.n) + i]);
  pr.visible = true;
  return pr;
}

const float kC0 = 0.28209479177387814;
const float kC1 = 0.4886025119029199;
const float kC2[5] = float[5](1.0925484305920792, -1.0925484305920792, 0.31539156525252005, -1.0925484305920792,
                              0.5462742152960396);
const float kC3[7] = float[7](-0.5900435899266435, 2.890611442640554, -0.4570457994644658, 0.3731763325901154,
                              -0.4570457994644658, 1.445305721320277, -0.5900435899266435);

int sh_coeffs(int degree) { return (degree + 1) * (degree + 1); }

void sh_basis(int degree, vec3 d, out float y[16]) {
  const float x = d.x, Y = d.y, z = d.z;
  y[0] = kC0;
  if (degree < 1) return;
  y[1] = -kC1 * Y, y[2] = kC1 * z, y[3] = -kC1 * x;
  if (degree < 2) return;
  const float xx = x * x, yy = Y * Y, zz = z * z, xy = x * Y, yz = Y * z, xz = x * z;
  y[4] = kC2[0] * xy;
  y[5] = kC2[1] * yz;
  y[6] = kC2[2] * (2.0 * zz - xx - yy);
  y[7] = kC2[3] * xz;
  y[8] = kC2[4] * (xx - yy);
  if (degree < 3) return;
  y[9] = kC3[0] * Y * (3.0 * xx - yy);
  y[10] = kC3[1] * xy * z;
  y[11] = kC3[2] * Y * (4.0 * zz - xx - yy);
  y[12] = kC3[3] * z * (2.0 * zz - 3.0 * xx - 3.0 * yy);
  y[13] = kC3[4] * x * (4.0 * zz - xx - yy);
  y[14] = kC3[5] * z * (xx - yy);
  y[15] = kC3[6] * x * (xx - 3.0 * yy);
}

// dY_k/d(x, y, z) of the SH polynomials.
void sh_basis_grad(int degree, vec3 d, out vec3 g[16]) {
  const float x = d.x, Y = d.y, z = d.z;
  g[0] = vec3(0);
  if (degree < 1) return;
  g[1] = vec3(0, -kC1, 0), g[2] = vec3(0, 0, kC1), g[3] = vec3(-kC1, 0, 0);
  if (degree < 2) return;
  const float xx = x * x, yy = Y * Y, zz = z * z, xy = x * Y, yz = Y * z, xz = x * z;
  g[4] = kC2[0] * vec3(Y, x, 0);
  g[5] = kC2[1] * vec3(0, z, Y);
  g[6] = kC2[2] * vec3(-2.0 * x, -2.0 * Y, 4.0 * z);
  g[7] = kC2[3] * vec3(z, 0, x);
  g[8] = kC2[4] * vec3(2.0 * x, -2.0 * Y, 0);
  if (degree < 3) return;
  g[9] = kC3[0] * vec3(6.0 * xy, 3.0 * xx - 3.0 * yy, 0);
  g[10] = kC3[1] * vec3(yz, xz, xy);
  g[11] = kC3[2] * vec3(-2.0 * xy, 4.0 * zz - xx - 3.0 * yy, 8.0 * yz);
  g[12] = kC3[3] * vec3(-6.0 * xz, -6.0 * yz, 6.0 * zz - 3.0 * xx - 3.0 * yy);
  g[13] = kC3[4] * vec3(4.0 * zz - 3.0 * xx - yy, -2.0 * xy, 8.0 * xz);
  g[14] = kC3[5] * vec3(2.0 * xz, -2.0 * yz, xx - yy);
  g[15] = kC3[6] * vec3(3.0 * xx - 3.0 * yy, -6.0 * xy, 0);
}

// Unit view direction of Gaussian i and the distance it was normalised by.
vec3 view_dir(uint i, out float n) {
  const vec3 dir = g_mean(i) - cam_center();
  n = length(dir);
  return n > 0.0 ? dir / n : vec3(0, 0, 1);
}

float sh_rest(uint i, int k, int ch) { return pc.gauss.v[off_rest(pc.n) + 45u * i + uint(3 * (k - 1) + ch)]; }

// Colour before the clamp at 0.
vec3 sh_color_raw(uint i, int degree) {
  float n;
  const vec3 d = view_dir(i, n);
  float y[16];
  sh_basis(degree, d, y);
  const uint o0 = off_sh0(pc.n) + 3u * i;
  vec3 c = vec3(pc.gauss.v[o0], pc.gauss.v[o0 + 1u], pc.gauss.v[o0 + 2u]) * y[0];
  for (int k = 1; k < sh_coeffs(degree); ++k)
    for (int ch = 0; ch < 3; ++ch) c[ch] += sh_rest(i, k, ch) * y[k];
  return c + vec3(0.5);
}
