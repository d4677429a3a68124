// The video panel's picture: the frame texture and the VO overlays (thousands
// of keypoints as GL_POINTS, match lines as instanced quads, from one vertex
// buffer each) drawn by the programs in shaders/ straight into the bound framebuffer,
// from an ImGui draw callback (VideoPanel), so the picture is drawn once where
// it is shown. Geometry is uploaded only when its version changes.
//
//   VideoCanvas canvas;                       // current context must be GL 3.3+ (see available())
//   canvas.Draw({.width_px = 960, .height_px = 540}, &frame_texture, geometry, placement);
#pragma once

#include <cstdint>
#include <vector>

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
  float line_width_px = 1;            // match line width on the canvas, pixels
  uint64_t version = 0;               // change it whenever the contents change
};

struct CanvasRequest {
  int width_px = 0, height_px = 0;  // the picture's size, framebuffer pixels
  uint64_t frame_version = 0;       // changes when the frame texture was re-uploaded (VideoPanel's damage notes)
  float dim = 1.0f;                 // frame brightness factor under the overlays
};

// Where Draw puts the picture in the bound framebuffer.
struct CanvasPlacement {
  int x_px = 0, y_px = 0;              // the picture's top-left corner, pixels from the framebuffer's top-left
  int framebuffer_height_px = 0;       // to turn rows into GL's bottom-up ones
  int scissor_gl[4] = {0, 0, 0, 0};    // glScissor box (x, y from the bottom, w, h): nothing is drawn outside
};

class VideoCanvas {
 public:
  VideoCanvas();  // never throws: on failure available() is false and error() says why
  ~VideoCanvas();
  VideoCanvas(const VideoCanvas&) = delete;
  VideoCanvas& operator=(const VideoCanvas&) = delete;

  bool available() const { return available_; }
  const std::string& error() const { return error_; }
  // Draws the frame (`frame` may be null or empty: a dark background) and the
  // overlays into the bound framebuffer at `at`. Restores the state it changes.
  void Draw(const CanvasRequest& request, const Texture* frame, const OverlayGeometry& geometry,
            const CanvasPlacement& at);
  // How many times Draw drew.
  int64_t draws() const { return draws_; }

 private:
  void Upload(const OverlayGeometry& g);
  void DrawContent(const CanvasRequest& request, const Texture* frame, const OverlayGeometry& g);

  bool available_ = false;
  std::string error_;
  ShaderProgram frame_program_, point_program_, line_program_;
  GLuint empty_vao_ = 0;
  GLuint vao_[2] = {0, 0}, vbo_[2] = {0, 0};  // points, lines
  GLsizei counts_[2] = {0, 0};
  uint64_t uploaded_version_ = ~0ull;
  int64_t draws_ = 0;
};

}  // namespace egonav::ui
