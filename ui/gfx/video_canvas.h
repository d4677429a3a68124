// The video panel's picture: the frame texture and the VO overlays (thousands
// of keypoints as GL_POINTS, match lines as GL_LINES, from one vertex buffer
// each) drawn by the programs in shaders/ into a colour texture that the panel
// shows with ImGui::Image. The canvas re-renders only when the frame, the
// overlay geometry or the size changes; geometry is uploaded only when its
// version changes.
//
//   VideoCanvas canvas;                       // current context must be GL 3.3+ (see available())
//   canvas.Render({.width_px = 960, .height_px = 540, .frame_version = f}, &frame_texture, geometry);
//   ImGui::Image(canvas.imgui_id(), size, VideoCanvas::kUv0, VideoCanvas::kUv1);
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "ui/gfx/gl.h"
#include "ui/gfx/shader_program.h"
#include "ui/gfx/texture.h"

namespace egonav::ui {

// One overlay vertex: a position in the overlay's image space (pixels, origin
// top-left, y down) and an ImU32 colour (IM_COL32 layout, bytes R G B A).
struct OverlayVertex {
  float x_px = 0, y_px = 0;
  uint32_t rgba = 0;
};

struct OverlayGeometry {
  float image_width_px = 1, image_height_px = 1;  // the space positions are in (VO resolution)
  std::vector<OverlayVertex> points;  // one per keypoint
  std::vector<OverlayVertex> lines;   // two per segment
  float point_size_px = 5;            // dot diameter on the canvas, pixels
  uint64_t version = 0;               // change it whenever the contents change
};

struct CanvasRequest {
  int width_px = 0, height_px = 0;  // canvas size, pixels (the on-screen size of the picture)
  uint64_t frame_version = 0;       // changes when the frame texture was re-uploaded
  float dim = 1.0f;                 // frame brightness factor under the overlays
};

class VideoCanvas {
 public:
  VideoCanvas();  // never throws: on failure available() is false and error() says why
  ~VideoCanvas();
  VideoCanvas(const VideoCanvas&) = delete;
  VideoCanvas& operator=(const VideoCanvas&) = delete;

  bool available() const { return available_; }
  const std::string& error() const { return error_; }
  // Draws into the canvas texture; `frame` may be null or empty (dark background).
  // Restores the framebuffer, viewport, program and blend state it changes.
  void Render(const CanvasRequest& request, const Texture* frame, const OverlayGeometry& geometry);
  // How many times Render actually drew (it skips unchanged requests).
  int64_t draws() const { return draws_; }

  void* imgui_id() const { return reinterpret_cast<void*>(static_cast<intptr_t>(color_)); }
  // GL's first texture row is the bottom one: show with these UVs.
  static constexpr float kUv0[2] = {0, 1}, kUv1[2] = {1, 0};
  int width() const { return width_; }
  int height() const { return height_; }
  cv::Mat ReadBgr() const;  // the canvas as BGR, top row first (tests)

 private:
  void Resize(int w, int h);
  void Upload(const OverlayGeometry& g);

  bool available_ = false;
  std::string error_;
  ShaderProgram frame_program_, point_program_, line_program_;
  GLuint fbo_ = 0, color_ = 0, empty_vao_ = 0;
  GLuint vao_[2] = {0, 0}, vbo_[2] = {0, 0};  // points, lines
  GLsizei counts_[2] = {0, 0};
  int width_ = 0, height_ = 0;
  uint64_t uploaded_version_ = ~0ull;
  CanvasRequest last_{};
  uint64_t last_geometry_ = ~0ull;
  bool last_had_frame_ = false;
  int64_t draws_ = 0;
};

}  // namespace egonav::ui
