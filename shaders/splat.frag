#version 330 core
// Gaussian footprint with the CPU rasterizer's alpha rules; premultiplied output for
// back-to-front blending (ONE, ONE_MINUS_SRC_ALPHA). Mode 1 writes depth instead of colour.
in vec2 v_d;
flat in vec3 v_conic;
flat in vec3 v_color;
flat in float v_opacity;
flat in float v_depth;
uniform int u_mode;  // 0 colour, 1 depth
out vec4 o_color;

void main() {
  float sigma = 0.5 * (v_conic.x * v_d.x * v_d.x + v_conic.z * v_d.y * v_d.y) + v_conic.y * v_d.x * v_d.y;
  if (sigma < 0.0) discard;
  float alpha = min(0.99, v_opacity * exp(-sigma));
  if (alpha < 1.0 / 255.0) discard;
  vec3 value = u_mode == 1 ? vec3(v_depth) : v_color;
  o_color = vec4(value * alpha, alpha);
}
