#version 330 core
// Round keypoint dots with a thin dark rim, so they read on bright and dark
// video alike.
in vec4 v_color;
out vec4 o_color;
void main() {
  float r = length(gl_PointCoord * 2.0 - 1.0);
  if (r > 1.0) discard;
  o_color = r > 0.72 ? vec4(0.0, 0.0, 0.0, 0.85 * v_color.a) : v_color;
}
