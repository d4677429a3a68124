#version 330 core
// The video frame as a viewport-filling quad generated from gl_VertexID (draw
// 4 vertices as a triangle strip; no vertex buffer). v_uv.y = 0 is the image's
// top row, which Texture uploads first.
out vec2 v_uv;
void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
  v_uv = corner;
  gl_Position = vec4(corner.x * 2.0 - 1.0, 1.0 - corner.y * 2.0, 0.0, 1.0);
}
