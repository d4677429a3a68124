#version 330 core
// Overlay vertices in image pixels (origin top-left, x right, y down) of the
// space given by u_image_size_px (VO resolution), mapped onto the viewport.
layout(location = 0) in vec2 a_pos_px;
layout(location = 1) in vec4 a_color;  // RGBA8, normalised
uniform vec2 u_image_size_px;
uniform float u_point_size_px;  // GL_POINTS diameter, framebuffer pixels
out vec4 v_color;
void main() {
  vec2 n = a_pos_px / u_image_size_px;
  gl_Position = vec4(n.x * 2.0 - 1.0, 1.0 - n.y * 2.0, 0.0, 1.0);
  gl_PointSize = u_point_size_px;
  v_color = a_color;
}
