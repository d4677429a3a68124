#include "ui/gfx/incremental_renderer.h"

#include <cmath>
#include <cstdlib>

#include <backends/imgui_impl_opengl3.h>

#include "ui/gfx/texture_registry.h"

namespace egonav::ui {
namespace {

// A clip rectangle from which the backend computes exactly `r` as its scissor.
ImVec4 ClipFor(const PixelRect& r) {
  return {static_cast<float>(r.x0), static_cast<float>(r.y0), static_cast<float>(r.x1), static_cast<float>(r.y1)};
}

void ScissorTo(const PixelRect& r, int fb_height) { glScissor(r.x0, fb_height - r.y1, r.x1 - r.x0, r.y1 - r.y0); }

}  // namespace

PixelRect BackendScissor(const ImVec4& clip, const ImDrawData& draw) {
  const ImVec2 off = draw.DisplayPos, scale = draw.FramebufferScale;
  const int fb_height = static_cast<int>(draw.DisplaySize.y * scale.y);
  const ImVec2 min((clip.x - off.x) * scale.x, (clip.y - off.y) * scale.y);
  const ImVec2 max((clip.z - off.x) * scale.x, (clip.w - off.y) * scale.y);
  if (max.x <= min.x || max.y <= min.y) return {};
  const int x = static_cast<int>(min.x);
  const int y_gl = static_cast<int>(static_cast<float>(fb_height) - max.y);
  const int w = static_cast<int>(max.x - min.x), h = static_cast<int>(max.y - min.y);
  return {x, fb_height - (y_gl + h), x + w, fb_height - y_gl};
}

IncrementalRenderer::IncrementalRenderer() {
  const char* full = std::getenv("EGONAV_FULL_REDRAW");
  incremental_ = !(full && *full && *full != '0');
}

IncrementalRenderer::~IncrementalRenderer() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (color_) glDeleteTextures(1, &color_);
}

void IncrementalRenderer::Resize(int w, int h) {
  if (w == buffer_width_ && h == buffer_height_ && fbo_) return;
  if (!fbo_) glGenFramebuffers(1, &fbo_);
  if (!color_) glGenTextures(1, &color_);
  glBindTexture(GL_TEXTURE_2D, color_);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
  buffer_width_ = w;
  buffer_height_ = h;
  damage_.Invalidate();
}

namespace {

// The pixels fully painted by the two triangles from `idx` when they are an
// axis-aligned rectangle of opaque colour (ImGui's PrimRect / PrimRectUV
// layout: a b c, a c d) on opaque texels; empty otherwise. Such a rectangle
// hides everything drawn under it: source alpha 1 replaces colour and alpha.
PixelRect OpaqueQuadPixels(const ImDrawList& list, const ImDrawCmd& cmd, const ImDrawIdx* idx) {
  if (idx[3] != idx[0] || idx[4] != idx[2]) return {};
  const ImDrawVert* v = list.VtxBuffer.Data + cmd.VtxOffset;
  const ImDrawVert &a = v[idx[0]], &b = v[idx[1]], &c = v[idx[2]], &d = v[idx[5]];
  if (a.pos.y != b.pos.y || b.pos.x != c.pos.x || c.pos.y != d.pos.y || d.pos.x != a.pos.x) return {};
  if (a.pos.x >= c.pos.x || a.pos.y >= c.pos.y) return {};
  for (const ImDrawVert* p : {&a, &b, &c, &d})
    if ((p->col & IM_COL32_A_MASK) != IM_COL32_A_MASK) return {};
  const auto texture = reinterpret_cast<uintptr_t>(cmd.TextureId);
  if (!TextureIsOpaque(texture)) {
    // The font atlas is opaque at its white pixel, which solid fills sample.
    const ImFontAtlas& fonts = *ImGui::GetIO().Fonts;
    if (cmd.TextureId != fonts.TexID) return {};
    for (const ImDrawVert* p : {&a, &b, &c, &d})
      if (p->uv.x != fonts.TexUvWhitePixel.x || p->uv.y != fonts.TexUvWhitePixel.y) return {};
  }
  // Pixels whose centres are inside, for any rounding of the edges.
  return {static_cast<int>(std::ceil(a.pos.x)), static_cast<int>(std::ceil(a.pos.y)),
          static_cast<int>(std::floor(c.pos.x)), static_cast<int>(std::floor(c.pos.y))};
}


}  // namespace

// Per rectangle, the last opaque rectangle that covers it: nothing drawn
// before that can show there. (The video picture covers its window's
// background and letterbox; without this they were drawn under it each frame.)
std::vector<IncrementalRenderer::DrawPosition> IncrementalRenderer::FirstVisible(const ImDrawData& draw, const std::vector<PixelRect>& rects) const {
  std::vector<DrawPosition> first(rects.size());
  for (int l = 0; l < draw.CmdListsCount; ++l) {
    const ImDrawList& list = *draw.CmdLists[l];
    const std::vector<PixelRect>& boxes = damage_.TriangleBoxes(static_cast<size_t>(l));
    size_t triangle = 0;
    for (const ImDrawCmd& cmd : list.CmdBuffer) {
      if (cmd.UserCallback) {  // a callback noted opaque paints its whole clip rectangle
        const PixelRect painted = BackendScissor(cmd.ClipRect, draw);
        if (cmd.UserCallback != ImDrawCallback_ResetRenderState &&
            TextureIsOpaque(reinterpret_cast<uintptr_t>(cmd.UserCallbackData)))
          for (size_t r = 0; r < rects.size(); ++r)
            if (Contains(painted, rects[r])) first[r] = {l, triangle};
        ++triangle;
        continue;
      }
      const size_t triangles = cmd.ElemCount / 3;
      const PixelRect scissor = BackendScissor(cmd.ClipRect, draw);
      for (size_t t = 0; t + 1 < triangles; ++t) {
        const PixelRect& box = boxes[triangle + t];
        for (size_t r = 0; r < rects.size(); ++r) {
          if (!Contains(box, rects[r])) continue;  // cheap test first: the box holds the quad's pixels
          const PixelRect painted = Intersect(OpaqueQuadPixels(list, cmd, list.IdxBuffer.Data + cmd.IdxOffset + 3 * t), scissor);
          if (Contains(painted, rects[r])) first[r] = {l, triangle + t};
        }
      }
      triangle += triangles;
    }
  }
  return first;
}

// Draws every command cut to `rects` (disjoint, so no pixel is drawn twice),
// keeping the commands' order: what lands inside the rectangles is what a
// whole-frame draw puts there. Of each command only the triangles whose box
// meets a rectangle, and are not hidden under a later opaque rectangle, are
// drawn: a software rasteriser spends as much on a triangle the scissor
// rejects as on a small one it draws, and a plot's thousands of line segments
// would otherwise all be set up again to redraw the cursor moving over it.
void IncrementalRenderer::DrawWithin(ImDrawData& draw, const std::vector<PixelRect>& rects) {
  const std::vector<DrawPosition> first = FirstVisible(draw, rects);
  clipped_cmds_.resize(static_cast<size_t>(draw.CmdListsCount));
  clipped_idx_.resize(static_cast<size_t>(draw.CmdListsCount));
  for (int l = 0; l < draw.CmdListsCount; ++l) {
    ImDrawList& list = *draw.CmdLists[l];
    const std::vector<PixelRect>& boxes = damage_.TriangleBoxes(static_cast<size_t>(l));
    ImVector<ImDrawCmd>& cmds = clipped_cmds_[static_cast<size_t>(l)];
    ImVector<ImDrawIdx>& idx = clipped_idx_[static_cast<size_t>(l)];
    cmds.resize(0);
    idx.resize(0);
    size_t triangle = 0;  // the command's first entry in `boxes`
    for (const ImDrawCmd& cmd : list.CmdBuffer) {
      if (cmd.UserCallback == ImDrawCallback_ResetRenderState) {  // state, not pixels
        cmds.push_back(cmd);
        ++triangle;
        continue;
      }
      if (cmd.UserCallback) {  // draws within its clip rectangle: narrowed to each rectangle's part
        const PixelRect scissor = BackendScissor(cmd.ClipRect, draw);
        for (size_t r = 0; r < rects.size(); ++r) {
          const PixelRect part = Intersect(scissor, rects[r]);
          if (part.empty() || DrawPosition{l, triangle} < first[r]) continue;
          cmds.push_back(cmd);
          cmds.back().ClipRect = ClipFor(part);
        }
        ++triangle;
        continue;
      }
      const size_t triangles = cmd.ElemCount / 3;
      const PixelRect scissor = BackendScissor(cmd.ClipRect, draw);
      for (size_t r = 0; r < rects.size(); ++r) {
        const PixelRect part = Intersect(scissor, rects[r]);
        if (part.empty()) continue;
        const int start = idx.Size;
        for (size_t t = 0; t < triangles; ++t) {
          if (DrawPosition{l, triangle + t} < first[r] || !Overlap(boxes[triangle + t], part)) continue;
          const ImDrawIdx* tri = list.IdxBuffer.Data + cmd.IdxOffset + 3 * t;
          idx.push_back(tri[0]);
          idx.push_back(tri[1]);
          idx.push_back(tri[2]);
        }
        if (idx.Size == start) continue;
        cmds.push_back(cmd);
        ImDrawCmd& added = cmds.back();
        added.ClipRect = ClipFor(part);
        added.IdxOffset = static_cast<unsigned int>(start);
        added.ElemCount = static_cast<unsigned int>(idx.Size - start);
      }
      triangle += triangles;
    }
    list.CmdBuffer.swap(cmds);
    list.IdxBuffer.swap(idx);
  }
  ImGui_ImplOpenGL3_RenderDrawData(&draw);
  for (int l = 0; l < draw.CmdListsCount; ++l) {
    draw.CmdLists[l]->CmdBuffer.swap(clipped_cmds_[static_cast<size_t>(l)]);
    draw.CmdLists[l]->IdxBuffer.swap(clipped_idx_[static_cast<size_t>(l)]);
  }
}

void IncrementalRenderer::Render(ImDrawData& draw, GLuint target_fbo, const std::array<float, 4>& clear_rgba,
                                 KeptFrame kept) {
  const int w = static_cast<int>(draw.DisplaySize.x * draw.FramebufferScale.x);
  const int h = static_cast<int>(draw.DisplaySize.y * draw.FramebufferScale.y);
  if (w <= 0 || h <= 0) return;
  if (kept != last_kept_) damage_.Invalidate();
  last_kept_ = kept;
  const bool own_buffer = kept == KeptFrame::kOwnBuffer;
  if (own_buffer) Resize(w, h);
  std::vector<PixelRect> rects = damage_.Update(draw);
  // The clip arithmetic above assumes ImGui's pixels are the framebuffer's.
  const bool exact = draw.DisplayPos.x == 0 && draw.DisplayPos.y == 0 && draw.FramebufferScale.x == 1 &&
                     draw.FramebufferScale.y == 1;
  if (!exact) damage_.Invalidate();  // nor is this frame a baseline for the next
  const bool whole = !incremental_ || !exact;
  if (whole) rects = {PixelRect{0, 0, w, h}};

  glBindFramebuffer(GL_FRAMEBUFFER, own_buffer ? fbo_ : target_fbo);
  glViewport(0, 0, w, h);
  glClearColor(clear_rgba[0], clear_rgba[1], clear_rgba[2], clear_rgba[3]);
  glEnable(GL_SCISSOR_TEST);
  for (const PixelRect& r : rects) {
    ScissorTo(r, h);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  glDisable(GL_SCISSOR_TEST);
  if (whole) ImGui_ImplOpenGL3_RenderDrawData(&draw);
  else if (!rects.empty()) DrawWithin(draw, rects);

  if (own_buffer) {  // (the backend restored the scissor test to off: it applies to blits too)
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target_fbo);
    glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, target_fbo);

  last_rects_ = std::move(rects);
  last_.width_px = w;
  last_.height_px = h;
  last_.rects = static_cast<int>(last_rects_.size());
  last_.pixels_redrawn = 0;
  for (const PixelRect& r : last_rects_) last_.pixels_redrawn += r.area();
  last_.pixels_total = int64_t{w} * h;
}

}  // namespace egonav::ui
