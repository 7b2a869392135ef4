#version 330 core
// "Centres" render mode: every Gaussian as a point at its mean, coloured by its DC term.
layout(location = 0) in uint a_index;
uniform sampler2D u_data;
uniform int u_tex_width;
uniform mat4 u_view_proj;
uniform float u_point_size;
out vec4 v_color;
const int kTexels = 15;
vec4 fetch(int k) {
  int i = int(a_index) * kTexels + k;
  return texelFetch(u_data, ivec2(i % u_tex_width, i / u_tex_width), 0);
}
void main() {
  vec4 t0 = fetch(0), t3 = fetch(3);
  gl_Position = u_view_proj * vec4(t0.xyz, 1.0);
  gl_PointSize = u_point_size;
  v_color = vec4(max(0.28209479177387814 * t3.xyz + 0.5, vec3(0.0)), 1.0);
}
