#version 330 core
// Turns the float splat target into a displayable image: colour (already over the background),
// expected depth (sum w z / alpha) as a colour ramp, or accumulated alpha.
uniform sampler2D u_accum;
uniform int u_mode;          // 0 colour, 1 depth, 2 alpha
uniform vec2 u_depth_range;  // near, far of the ramp
uniform vec3 u_background;
out vec4 o_color;

vec3 ramp(float t) {
  t = clamp(t, 0.0, 1.0);
  return clamp(vec3(1.5 - abs(4.0 * t - 3.0), 1.5 - abs(4.0 * t - 2.0), 1.5 - abs(4.0 * t - 1.0)), 0.0, 1.0);
}

void main() {
  vec4 v = texelFetch(u_accum, ivec2(gl_FragCoord.xy), 0);
  vec3 c;
  if (u_mode == 1) {
    float d = v.r / max(v.a, 1e-10);
    c = v.a > 1e-3 ? ramp((d - u_depth_range.x) / max(u_depth_range.y - u_depth_range.x, 1e-6)) * v.a +
                         u_background * (1.0 - v.a)
                   : u_background;
  } else if (u_mode == 2) {
    c = vec3(v.a);
  } else {
    c = v.rgb;
  }
  o_color = vec4(c, 1.0);
}
