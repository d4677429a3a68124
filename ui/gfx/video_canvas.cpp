#include "ui/gfx/video_canvas.h"

#include <cstddef>


namespace egonav::ui {
namespace {

// GL state the canvas touches, restored after drawing so ImGui's frame is unaffected.
struct SavedState {
  GLint program = 0, vao = 0, array_buffer = 0, texture = 0, active_texture = 0;
  GLint viewport[4] = {}, scissor_box[4] = {};
  GLboolean blend = GL_FALSE, scissor = GL_FALSE, depth = GL_FALSE;
  GLint blend_src_rgb = 0, blend_dst_rgb = 0, blend_src_a = 0, blend_dst_a = 0;
  SavedState() {
    glGetIntegerv(GL_CURRENT_PROGRAM, &program);
    glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &vao);
    glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &array_buffer);
    glGetIntegerv(GL_ACTIVE_TEXTURE, &active_texture);
    glActiveTexture(GL_TEXTURE0);
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &texture);
    glGetIntegerv(GL_VIEWPORT, viewport);
    glGetIntegerv(GL_SCISSOR_BOX, scissor_box);
    blend = glIsEnabled(GL_BLEND);
    scissor = glIsEnabled(GL_SCISSOR_TEST);
    depth = glIsEnabled(GL_DEPTH_TEST);
    glGetIntegerv(GL_BLEND_SRC_RGB, &blend_src_rgb);
    glGetIntegerv(GL_BLEND_DST_RGB, &blend_dst_rgb);
    glGetIntegerv(GL_BLEND_SRC_ALPHA, &blend_src_a);
    glGetIntegerv(GL_BLEND_DST_ALPHA, &blend_dst_a);
  }
  ~SavedState() {
    glUseProgram(program);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, array_buffer);
    glBindTexture(GL_TEXTURE_2D, texture);
    glActiveTexture(active_texture);
    glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
    glScissor(scissor_box[0], scissor_box[1], scissor_box[2], scissor_box[3]);
    blend ? glEnable(GL_BLEND) : glDisable(GL_BLEND);
    scissor ? glEnable(GL_SCISSOR_TEST) : glDisable(GL_SCISSOR_TEST);
    depth ? glEnable(GL_DEPTH_TEST) : glDisable(GL_DEPTH_TEST);
    glBlendFuncSeparate(blend_src_rgb, blend_dst_rgb, blend_src_a, blend_dst_a);
  }
};

}  // namespace

VideoCanvas::VideoCanvas() {
  if (!HasGl33()) {
    error_ = "OpenGL 3.3 is not available";
    return;
  }
  try {
    frame_program_ = ShaderProgram::FromFiles("frame.vert", "frame.frag");
    point_program_ = ShaderProgram::FromFiles("overlay.vert", "overlay_point.frag");
    line_program_ = ShaderProgram::FromFiles("overlay_segment.vert", "overlay_line.frag");
  } catch (const std::exception& e) {
    error_ = e.what();
    return;
  }
  GLint saved_vao = 0, saved_buffer = 0;
  glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &saved_vao);
  glGetIntegerv(GL_ARRAY_BUFFER_BINDING, &saved_buffer);
  glGenVertexArrays(1, &empty_vao_);
  glGenVertexArrays(2, vao_);
  glGenBuffers(2, vbo_);
  // Points: one vertex each. Lines: one instance per segment, its two
  // vertices read as the instance's ends (overlay_segment.vert).
  const GLsizei point_stride = sizeof(OverlayVertex), segment_stride = 2 * sizeof(OverlayVertex);
  const auto attribute = [](GLuint location, GLint size, GLenum type, GLboolean normalised, GLsizei stride,
                            size_t offset, GLuint divisor) {
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, size, type, normalised, stride, reinterpret_cast<void*>(offset));
    glVertexAttribDivisor(location, divisor);
  };
  glBindVertexArray(vao_[0]);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_[0]);
  attribute(0, 2, GL_FLOAT, GL_FALSE, point_stride, offsetof(OverlayVertex, x_px), 0);
  attribute(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, point_stride, offsetof(OverlayVertex, rgba), 0);
  glBindVertexArray(vao_[1]);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_[1]);
  attribute(0, 2, GL_FLOAT, GL_FALSE, segment_stride, offsetof(OverlayVertex, x_px), 1);
  attribute(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, segment_stride, offsetof(OverlayVertex, rgba), 1);
  attribute(2, 2, GL_FLOAT, GL_FALSE, segment_stride, sizeof(OverlayVertex) + offsetof(OverlayVertex, x_px), 1);
  glBindVertexArray(saved_vao);
  glBindBuffer(GL_ARRAY_BUFFER, saved_buffer);
  available_ = true;
}

VideoCanvas::~VideoCanvas() {
  if (empty_vao_) glDeleteVertexArrays(1, &empty_vao_);
  if (vao_[0]) glDeleteVertexArrays(2, vao_);
  if (vbo_[0]) glDeleteBuffers(2, vbo_);
}

void VideoCanvas::Upload(const OverlayGeometry& g) {
  if (uploaded_version_ == g.version) return;
  const std::vector<OverlayVertex>* data[2] = {&g.points, &g.lines};
  for (int i = 0; i < 2; ++i) {
    glBindBuffer(GL_ARRAY_BUFFER, vbo_[i]);
    // Orphan and refill: the driver need not wait for the previous draw.
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data[i]->size() * sizeof(OverlayVertex)),
                 data[i]->empty() ? nullptr : data[i]->data(), GL_STREAM_DRAW);
    counts_[i] = static_cast<GLsizei>(data[i]->size());
  }
  uploaded_version_ = g.version;
}

void VideoCanvas::Draw(const CanvasRequest& req, const Texture* frame, const OverlayGeometry& g,
                       const CanvasPlacement& at) {
  if (!available_ || req.width_px <= 0 || req.height_px <= 0) return;
  SavedState saved;
  Upload(g);
  glViewport(at.x_px, at.framebuffer_height_px - (at.y_px + req.height_px), req.width_px, req.height_px);
  glEnable(GL_SCISSOR_TEST);  // wide points and lines reach past the viewport: keep them in the picture
  glScissor(at.scissor_gl[0], at.scissor_gl[1], at.scissor_gl[2], at.scissor_gl[3]);
  DrawContent(req, frame, g);
  ++draws_;
}

// The frame (or the dark background) and the overlays over the viewport.
void VideoCanvas::DrawContent(const CanvasRequest& req, const Texture* frame, const OverlayGeometry& g) {
  glDisable(GL_DEPTH_TEST);
  if (frame && !frame->empty()) {
    glDisable(GL_BLEND);
    glUseProgram(frame_program_.id());
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, frame->id());
    glUniform1i(frame_program_.Uniform("u_frame"), 0);
    glUniform1f(frame_program_.Uniform("u_dim"), req.dim);
    glBindVertexArray(empty_vao_);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  } else {
    glClearColor(0.04f, 0.04f, 0.05f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  // Alpha blends colour; destination alpha stays 1, so the picture is opaque.
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  if (counts_[1] >= 2) {
    glUseProgram(line_program_.id());
    glUniform2f(line_program_.Uniform("u_image_size_px"), g.image_width_px, g.image_height_px);
    glUniform2f(line_program_.Uniform("u_viewport_px"), static_cast<float>(req.width_px),
                static_cast<float>(req.height_px));
    glUniform1f(line_program_.Uniform("u_line_width_px"), g.line_width_px);
    glBindVertexArray(vao_[1]);
    glDrawArraysInstanced(GL_TRIANGLES, 0, 6, counts_[1] / 2);
  }
  if (counts_[0] > 0) {
    glEnable(GL_PROGRAM_POINT_SIZE);
    glUseProgram(point_program_.id());
    glUniform2f(point_program_.Uniform("u_image_size_px"), g.image_width_px, g.image_height_px);
    glUniform1f(point_program_.Uniform("u_point_size_px"), g.point_size_px);
    glBindVertexArray(vao_[0]);
    glDrawArrays(GL_POINTS, 0, counts_[0]);
    glDisable(GL_PROGRAM_POINT_SIZE);
  }
}

}  // namespace egonav::ui
