#version 330 core
// One instanced quad per Gaussian: EWA projection exactly as the CPU rasterizer (METHOD.md 2.1):
// 3-D covariance -> camera -> perspective Jacobian with FoV clamping -> + eps2d, 3-sigma quad.
// Per-Gaussian data live in an RGBA32F texture (GL 3.3 has no SSBOs), 15 texels each:
//   0: mean xyz, opacity   1: cov xx xy xz yy   2: cov yz zz   3..14: 48 SH floats (coef-major, rgb)
layout(location = 0) in uint a_index;

uniform sampler2D u_data;
uniform int u_tex_width;
uniform mat3 u_R;          // world -> camera
uniform vec3 u_t;
uniform vec3 u_center;     // camera centre in world
uniform vec4 u_K;          // fx fy cx cy (pixels)
uniform vec2 u_size;       // W H
uniform float u_eps2d;
uniform float u_near;
uniform int u_sh_degree;

out vec2 v_d;              // pixel offset from the 2-D mean
flat out vec3 v_conic;
flat out vec3 v_color;
flat out float v_opacity;
flat out float v_depth;

const int kTexels = 15;

vec4 fetch(int k) {
  int i = int(a_index) * kTexels + k;
  return texelFetch(u_data, ivec2(i % u_tex_width, i / u_tex_width), 0);
}

vec3 sh_color(vec3 d) {
  float sh[48];
  int n = (u_sh_degree + 1) * (u_sh_degree + 1);
  int texels = (n * 3 + 3) / 4;
  for (int k = 0; k < 12; ++k) {
    vec4 v = k < texels ? fetch(3 + k) : vec4(0.0);
    sh[4 * k] = v.x; sh[4 * k + 1] = v.y; sh[4 * k + 2] = v.z; sh[4 * k + 3] = v.w;
  }
  float Y[16];
  float x = d.x, y = d.y, z = d.z;
  float xx = x * x, yy = y * y, zz = z * z;
  Y[0] = 0.28209479177387814;
  Y[1] = -0.4886025119029199 * y; Y[2] = 0.4886025119029199 * z; Y[3] = -0.4886025119029199 * x;
  Y[4] = 1.0925484305920792 * x * y; Y[5] = -1.0925484305920792 * y * z;
  Y[6] = 0.31539156525252005 * (2.0 * zz - xx - yy); Y[7] = -1.0925484305920792 * x * z;
  Y[8] = 0.5462742152960396 * (xx - yy);
  Y[9] = -0.5900435899266435 * y * (3.0 * xx - yy); Y[10] = 2.890611442640554 * x * y * z;
  Y[11] = -0.4570457994644658 * y * (4.0 * zz - xx - yy);
  Y[12] = 0.3731763325901154 * z * (2.0 * zz - 3.0 * xx - 3.0 * yy);
  Y[13] = -0.4570457994644658 * x * (4.0 * zz - xx - yy); Y[14] = 1.445305721320277 * z * (xx - yy);
  Y[15] = -0.5900435899266435 * x * (xx - 3.0 * yy);
  vec3 c = vec3(0.0);
  for (int k = 0; k < n; ++k) c += Y[k] * vec3(sh[3 * k], sh[3 * k + 1], sh[3 * k + 2]);
  return max(c + 0.5, vec3(0.0));
}

void cull() {
  gl_Position = vec4(0.0, 0.0, 2.0, 1.0);  // outside the clip volume: no fragments
  v_d = vec2(0.0); v_conic = vec3(0.0); v_color = vec3(0.0); v_opacity = 0.0; v_depth = 0.0;
}

void main() {
  vec4 t0 = fetch(0), t1 = fetch(1), t2 = fetch(2);
  vec3 mean = t0.xyz;
  vec3 p = u_R * mean + u_t;
  if (p.z < u_near) { cull(); return; }
  mat3 S = mat3(t1.x, t1.y, t1.z,
                t1.y, t1.w, t2.x,
                t1.z, t2.x, t2.y);
  mat3 C = u_R * S * transpose(u_R);
  float fx = u_K.x, fy = u_K.y, cx = u_K.z, cy = u_K.w;
  float tan_fx = 0.5 * u_size.x / fx, tan_fy = 0.5 * u_size.y / fy;
  float lim_xp = (u_size.x - cx) / fx + 0.3 * tan_fx, lim_xn = cx / fx + 0.3 * tan_fx;
  float lim_yp = (u_size.y - cy) / fy + 0.3 * tan_fy, lim_yn = cy / fy + 0.3 * tan_fy;
  float z = p.z;
  float tx = z * clamp(p.x / z, -lim_xn, lim_xp);
  float ty = z * clamp(p.y / z, -lim_yn, lim_yp);
  // J rows: (fx/z, 0, -fx tx/z^2), (0, fy/z, -fy ty/z^2)
  vec3 j0 = vec3(fx / z, 0.0, -fx * tx / (z * z));
  vec3 j1 = vec3(0.0, fy / z, -fy * ty / (z * z));
  vec3 Cj0 = C * j0, Cj1 = C * j1;
  float a = dot(j0, Cj0) + u_eps2d;
  float b = dot(j0, Cj1);
  float c = dot(j1, Cj1) + u_eps2d;
  float det = a * c - b * b;
  if (!(det > 0.0)) { cull(); return; }  // also NaN (a diverged Gaussian)
  float mid = 0.5 * (a + c);
  float lambda = mid + sqrt(max(0.1, mid * mid - det));
  float r = ceil(3.0 * sqrt(lambda));
  // Beyond Mahalanobis distance k the fragment shader discards anyway (alpha < 1/255), so the
  // quad is the bounding box of the k-ellipse inside the 3-sigma square: the same picture with
  // far fewer fragments for the many faint Gaussians MCMC keeps (llvmpipe is fill-rate bound).
  float opacity = t0.w;
  if (!(opacity * 255.0 >= 1.0)) { cull(); return; }
  float k = min(3.0, sqrt(2.0 * log(255.0 * opacity)));
  vec2 half_extent = min(vec2(r), ceil(k * sqrt(vec2(a, c))) + 1.0);
  vec2 m = vec2(fx * p.x / z + cx, fy * p.y / z + cy);
  // Non-finite or absurd quads (a Gaussian that diverged during training) stalled llvmpipe for
  // minutes per frame; nothing finite and on screen is dropped by this.
  if (isnan(r) || isinf(r) || r > 1.0e5 || any(isnan(m)) || any(isinf(m)) || any(greaterThan(abs(m), vec2(1.0e6)))) {
    cull();
    return;
  }
  vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1)) * 2.0 - 1.0;
  vec2 pix = m + corner * half_extent;
  gl_Position = vec4(2.0 * pix.x / u_size.x - 1.0, 1.0 - 2.0 * pix.y / u_size.y, 0.0, 1.0);
  v_d = corner * half_extent;
  v_conic = vec3(c / det, -b / det, a / det);
  v_opacity = t0.w;
  v_depth = z;
  v_color = sh_color(normalize(mean - u_center));
}
