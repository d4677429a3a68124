// Draws ImGui frames into a colour buffer kept from one frame to the next,
// redrawing only the rectangles whose pixels changed (draw_damage.h). The
// kept buffer is either the renderer's own, copied whole into the target
// framebuffer every frame, or the target itself when the target keeps its
// pixels (a window presented by copying rectangles to the screen instead of
// swapping: window_presenter.h). The result is pixel for pixel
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
  int width_px = 0, height_px = 0;  // the frame's size
  int rects = 0;               // rectangles redrawn
  int64_t pixels_redrawn = 0;  // their area
  int64_t pixels_total = 0;    // the display's
};

// The scissor box ImGui's OpenGL3 backend sets for a command with clip
// rectangle `clip` in `draw` (the backend's own float-to-int conversions),
// framebuffer pixels from the top-left: what a command can touch.
PixelRect BackendScissor(const ImVec4& clip, const ImDrawData& draw);

// Where the kept frame lives.
enum class KeptFrame {
  kOwnBuffer,  // the renderer's framebuffer, copied whole into the target each frame
  kInTarget,   // the target's own pixels, which nothing else touches between frames
};

class IncrementalRenderer {
 public:
  IncrementalRenderer();  // incremental unless $EGONAV_FULL_REDRAW is set (A/B comparisons)
  ~IncrementalRenderer();
  IncrementalRenderer(const IncrementalRenderer&) = delete;
  IncrementalRenderer& operator=(const IncrementalRenderer&) = delete;

  // Draws `draw` with ImGui's OpenGL3 backend so that `target_fbo` (0: the
  // window's back buffer), of the display's size, holds the frame. Leaves
  // `target_fbo` bound, the viewport set to the display and the clear colour
  // set to `clear_rgba`. `draw`'s commands are changed while it draws and
  // restored before it returns. Frames with a display offset or a scale
  // other than 1 (HiDPI) are drawn whole. A draw callback must draw only
  // inside its command's clip rectangle (which is narrowed to the part being
  // redrawn) and note its content in texture_registry.h under its
  // UserCallbackData; noted opaque, it must paint all of that rectangle.
  void Render(ImDrawData& draw, GLuint target_fbo, const std::array<float, 4>& clear_rgba,
              KeptFrame kept = KeptFrame::kOwnBuffer);
  // The rectangles the last Render redrew (what a presenter must show anew).
  const std::vector<PixelRect>& last_rects() const { return last_rects_; }
  // The next frame is drawn whole (the kept pixels were lost).
  void Invalidate() { damage_.Invalidate(); }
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
  int buffer_width_ = 0, buffer_height_ = 0;  // of fbo_
  RenderStats last_;
  std::vector<PixelRect> last_rects_;
  KeptFrame last_kept_ = KeptFrame::kOwnBuffer;
  // Per draw list: its commands cut to the rectangles, and the indices of the
  // triangles that reach into them.
  std::vector<ImVector<ImDrawCmd>> clipped_cmds_;
  std::vector<ImVector<ImDrawIdx>> clipped_idx_;
};

}  // namespace egonav::ui
