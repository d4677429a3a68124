// Draws ImGui frames into a colour buffer it keeps from one frame to the next,
// redrawing only the rectangles whose pixels changed (draw_damage.h), and
// copies the buffer to the target framebuffer. The result is pixel for pixel
// what drawing the whole frame gives (tests/ui/incremental_renderer_test.cpp
// checks it on the full studio), at a fraction of the cost when little moves:
// with software GL a frame costs what its pixels cost.
//
//   IncrementalRenderer renderer;              // after ImGui_ImplOpenGL3_Init
//   ImGui::Render();
//   renderer.Render(*ImGui::GetDrawData(), target_fbo, {0.08f, 0.08f, 0.09f, 1});
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <imgui.h>

#include "ui/gfx/draw_damage.h"
#include "ui/gfx/gl.h"

namespace egonav::ui {

struct RenderStats {
  int rects = 0;               // rectangles redrawn
  int64_t pixels_redrawn = 0;  // their area
  int64_t pixels_total = 0;    // the display's
};

class IncrementalRenderer {
 public:
  IncrementalRenderer();  // incremental unless $EGONAV_FULL_REDRAW is set (A/B comparisons)
  ~IncrementalRenderer();
  IncrementalRenderer(const IncrementalRenderer&) = delete;
  IncrementalRenderer& operator=(const IncrementalRenderer&) = delete;

  // Draws `draw` with ImGui's OpenGL3 backend and copies the frame into
  // `target_fbo` (0: the window's back buffer), which has the display's size.
  // Leaves `target_fbo` bound. `draw`'s clip rectangles are changed while it
  // draws and restored before it returns.
  void Render(ImDrawData& draw, GLuint target_fbo, const std::array<float, 4>& clear_rgba);
  // false: every frame is drawn whole.
  void set_incremental(bool on) { incremental_ = on; }
  bool incremental() const { return incremental_; }
  const RenderStats& last() const { return last_; }

 private:
  void Resize(int width_px, int height_px);
  // A place in the frame's drawing order: draw list, then triangle within it
  // (numbered as in DrawDamage::TriangleBoxes).
  struct DrawPosition {
    int list = 0;
    size_t triangle = 0;
    bool operator<(const DrawPosition& o) const { return list != o.list ? list < o.list : triangle < o.triangle; }
  };
  void DrawWithin(ImDrawData& draw, const std::vector<PixelRect>& rects);
  std::vector<DrawPosition> FirstVisible(const ImDrawData& draw, const std::vector<PixelRect>& rects) const;

  bool incremental_ = true;
  DrawDamage damage_;
  GLuint fbo_ = 0, color_ = 0;
  int width_ = 0, height_ = 0;
  RenderStats last_;
  // Per draw list: its commands cut to the rectangles, and the indices of the
  // triangles that reach into them.
  std::vector<ImVector<ImDrawCmd>> clipped_cmds_;
  std::vector<ImVector<ImDrawIdx>> clipped_idx_;
};

}  // namespace egonav::ui
