#version 330 core
// Samples the video frame; u_dim darkens it so dense overlays stay readable
// (1 = unchanged).
uniform sampler2D u_frame;
uniform float u_dim;
in vec2 v_uv;
out vec4 o_color;
void main() {
  o_color = vec4(texture(u_frame, v_uv).rgb * u_dim, 1.0);
}
