// Which pixels of an ImGui frame can differ from the frame before: the part a
// renderer that keeps the previous frame's pixels has to redraw.
//
// With software GL (llvmpipe under Xvfb, the studio's target machine) the
// cost of a frame is its pixels: while a video plays, the frame picture, a
// few cursors and some numbers change, and redrawing the other 90 % of a
// 1600x1000 window every frame is what kept the studio under 60 fps.
//
// The comparison is by content, triangle by triangle, in drawing order: a
// pixel's colour depends only on the ordered triangles that cover it (their
// vertices, clip rectangle, texture and the texture's content), so pixels
// outside every triangle that differs are unchanged. Within one draw list the
// common prefix and suffix of the two triangle sequences are skipped (text
// that grows by a glyph shifts the triangles after it without changing them);
// what is left is compared pairwise when both sides are as long, and taken
// whole otherwise.
//
//   DrawDamage damage;
//   ImGui::Render();
//   for (const PixelRect& r : damage.Update(*ImGui::GetDrawData())) { ...redraw r... }
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

struct ImDrawData;
struct ImDrawList;

namespace egonav::ui {

// Pixels [x0, x1) x [y0, y1), origin top-left, y down.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  int64_t area() const { return empty() ? 0 : int64_t{x1 - x0} * (y1 - y0); }
  bool operator==(const PixelRect&) const = default;
};
// Inline: the renderer calls these per triangle and rectangle.
inline PixelRect Intersect(const PixelRect& a, const PixelRect& b) {
  return {a.x0 > b.x0 ? a.x0 : b.x0, a.y0 > b.y0 ? a.y0 : b.y0, a.x1 < b.x1 ? a.x1 : b.x1, a.y1 < b.y1 ? a.y1 : b.y1};
}
inline bool Overlap(const PixelRect& a, const PixelRect& b) {
  return a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1;
}
// True when `inner` is empty or lies within `outer`.
inline bool Contains(const PixelRect& outer, const PixelRect& inner) {
  return inner.empty() || (outer.x0 <= inner.x0 && outer.y0 <= inner.y0 && outer.x1 >= inner.x1 && outer.y1 >= inner.y1);
}
PixelRect Union(const PixelRect& a, const PixelRect& b);

// A set of disjoint rectangles covering everything added, at most `max_rects`
// of them (nearby rectangles are merged into their bounding box: each extra
// rectangle costs the renderer a clear and a scissored draw per command).
class DamageRegion {
 public:
  DamageRegion(PixelRect bounds, int max_rects) : bounds_(bounds), max_rects_(max_rects < 1 ? 1 : max_rects) {}
  void Add(PixelRect r);
  void AddAll() { rects_ = {bounds_}; }
  const std::vector<PixelRect>& rects() const { return rects_; }
  int64_t area() const;

 private:
  void MergeOverlapping(size_t i);
  void MergeCheapestPair();
  PixelRect bounds_;
  int max_rects_;
  std::vector<PixelRect> rects_;
};

struct DrawDamageOptions {
  int max_rects = 8;  // rectangles handed to the renderer per frame
};

class DrawDamage {
 public:
  explicit DrawDamage(DrawDamageOptions options = {}) : options_(options) {}
  // The pixels of `draw` that may differ from the frame given to the previous
  // call. The first call, a new display size and the call after Invalidate()
  // return the whole display. Texture content versions come from
  // TextureContentVersion (ui/gfx/texture_registry.h).
  std::vector<PixelRect> Update(const ImDrawData& draw);
  // The next Update returns the whole display (the kept pixels were lost).
  void Invalidate() { valid_ = false; }
  // For draw list `list` of the frame last given to Update: per triangle in
  // drawing order (and one entry per callback command), the pixels it can
  // touch, clipped. Lets a renderer skip the triangles a rectangle misses.
  const std::vector<PixelRect>& TriangleBoxes(size_t list) const { return previous_[list].boxes; }

 private:
  // One draw list as the comparison needs it: per triangle, a hash of
  // everything that decides its pixels, and its clipped bounding box
  // (rounded outwards: a pixel is drawn when its centre is inside, so no
  // margin is needed; ImGui draws anti-aliasing fringes as triangles).
  struct ListSnapshot {
    const ImDrawList* list = nullptr;
    std::vector<uint64_t> hashes;
    std::vector<PixelRect> boxes;
  };
  static ListSnapshot Snapshot(const ImDrawData& draw, const ImDrawList& list, const PixelRect& display);
  static void Compare(const ListSnapshot& before, const ListSnapshot& after, DamageRegion& damage);
  static void AddAllBoxes(const ListSnapshot& s, size_t begin, size_t end, DamageRegion& damage);

  DrawDamageOptions options_;
  bool valid_ = false;
  PixelRect display_;
  std::vector<ListSnapshot> previous_;
};

}  // namespace egonav::ui
