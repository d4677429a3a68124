#version 330 core
// Match lines as quads, one instance per segment: a core-profile context
// draws GL_LINES one pixel wide only, which is a hairline at a 2x UI size.
// The segment's ends are in image pixels (origin top-left, y down) of the
// space u_image_size_px gives (VO resolution); the quad is widened across the
// segment by u_line_width_px framebuffer pixels.
layout(location = 0) in vec2 a_from_px;
layout(location = 1) in vec4 a_color;  // RGBA8, normalised
layout(location = 2) in vec2 a_to_px;
uniform vec2 u_image_size_px;
uniform vec2 u_viewport_px;
uniform float u_line_width_px;
out vec4 v_color;

vec2 ToNdc(vec2 p_px) {
  vec2 n = p_px / u_image_size_px;
  return vec2(n.x * 2.0 - 1.0, 1.0 - n.y * 2.0);
}

void main() {
  // Two triangles; per vertex: which end (0 from, 1 to) and which side (-1, 1).
  const vec2 kCorners[6] = vec2[6](vec2(0.0, -1.0), vec2(1.0, -1.0), vec2(1.0, 1.0),
                                   vec2(0.0, -1.0), vec2(1.0, 1.0), vec2(0.0, 1.0));
  vec2 corner = kCorners[gl_VertexID];
  vec2 from = ToNdc(a_from_px), to = ToNdc(a_to_px);
  vec2 along_px = (to - from) * 0.5 * u_viewport_px;
  float length_px = length(along_px);
  // A match that did not move has no direction: its quad is empty, as its line was.
  vec2 across_px = length_px > 1e-6 ? vec2(-along_px.y, along_px.x) / length_px : vec2(0.0);
  vec2 offset_ndc = across_px * (corner.y * 0.5 * u_line_width_px) * 2.0 / u_viewport_px;
  gl_Position = vec4(mix(from, to, corner.x) + offset_ndc, 0.0, 1.0);
  v_color = a_color;
}
