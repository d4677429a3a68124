#include "ui/gfx/draw_damage.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <imgui.h>

#include "ui/gfx/texture_registry.h"

namespace egonav::ui {

PixelRect Union(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

// ---- DamageRegion -----------------------------------------------------------

int64_t DamageRegion::area() const {
  int64_t a = 0;
  for (const PixelRect& r : rects_) a += r.area();
  return a;
}

void DamageRegion::Add(PixelRect r) {
  r = Intersect(r, bounds_);
  if (r.empty()) return;
  for (const PixelRect& e : rects_)
    if (Contains(e, r)) return;  // already covered: the common case for neighbouring glyphs
  rects_.push_back(r);
  MergeOverlapping(rects_.size() - 1);
  while (static_cast<int>(rects_.size()) > max_rects_) MergeCheapestPair();
}

// Grows rects_[i] over every rectangle it overlaps until the set is disjoint
// again (a pixel in two rectangles would be drawn twice, and blending twice is
// not drawing once).
void DamageRegion::MergeOverlapping(size_t i) {
  for (bool merged = true; merged;) {
    merged = false;
    for (size_t j = 0; j < rects_.size(); ++j) {
      if (j == i || !Overlap(rects_[i], rects_[j])) continue;
      rects_[i] = Union(rects_[i], rects_[j]);
      rects_.erase(rects_.begin() + static_cast<std::ptrdiff_t>(j));
      if (j < i) --i;
      merged = true;
      break;
    }
  }
}

void DamageRegion::MergeCheapestPair() {
  size_t best_i = 0, best_j = 1;
  int64_t best_cost = std::numeric_limits<int64_t>::max();
  for (size_t i = 0; i < rects_.size(); ++i)
    for (size_t j = i + 1; j < rects_.size(); ++j) {
      const int64_t cost = Union(rects_[i], rects_[j]).area() - rects_[i].area() - rects_[j].area();
      if (cost < best_cost) best_cost = cost, best_i = i, best_j = j;
    }
  rects_[best_i] = Union(rects_[best_i], rects_[best_j]);
  rects_.erase(rects_.begin() + static_cast<std::ptrdiff_t>(best_j));
  MergeOverlapping(best_i);
}

// ---- DrawDamage -------------------------------------------------------------

namespace {

uint64_t Mix(uint64_t h, uint64_t word) {
  h ^= word + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  return h * 0xff51afd7ed558ccdull;
}

template <typename T>
uint64_t Bits64(const T& a, const T& b) {
  static_assert(sizeof(T) == 4);
  uint32_t x, y;
  std::memcpy(&x, &a, 4);
  std::memcpy(&y, &b, 4);
  return (uint64_t{x} << 32) | y;
}

uint64_t HashVertex(uint64_t h, const ImDrawVert& v) {
  h = Mix(h, Bits64(v.pos.x, v.pos.y));
  h = Mix(h, Bits64(v.uv.x, v.uv.y));
  return Mix(h, v.col);
}

// Everything a command contributes to its triangles' pixels besides their vertices.
uint64_t HashCommandState(const ImDrawCmd& cmd) {
  const auto texture = reinterpret_cast<uintptr_t>(cmd.TextureId);
  uint64_t h = Mix(0, Bits64(cmd.ClipRect.x, cmd.ClipRect.y));
  h = Mix(h, Bits64(cmd.ClipRect.z, cmd.ClipRect.w));
  h = Mix(h, texture);
  h = Mix(h, TextureContentVersion(texture));
  return Mix(h, reinterpret_cast<uintptr_t>(cmd.UserCallback));
}

// A pixel coordinate from a float one, rounded down or up. Far-off values
// are clamped first (casting one beyond int's range is undefined); a value
// that is not a number gives `fallback`.
int ToPixel(float v, bool up, int fallback) {
  if (!std::isfinite(v)) return fallback;
  constexpr float kFar = 1e7f;
  v = std::clamp(v, -kFar, kFar);
  return static_cast<int>(up ? std::ceil(v) : std::floor(v));
}

// Framebuffer pixels that can hold the point set's pixels. A triangle with a
// vertex that is not a number gets its whole clip rectangle.
struct BoxBuilder {
  ImVec2 offset, scale;
  PixelRect Box(float x0, float y0, float x1, float y1, const PixelRect& fallback) const {
    return {ToPixel((x0 - offset.x) * scale.x, false, fallback.x0), ToPixel((y0 - offset.y) * scale.y, false, fallback.y0),
            ToPixel((x1 - offset.x) * scale.x, true, fallback.x1), ToPixel((y1 - offset.y) * scale.y, true, fallback.y1)};
  }
  PixelRect Clip(const ImVec4& clip, const PixelRect& display) const { return Box(clip.x, clip.y, clip.z, clip.w, display); }
  PixelRect Triangle(const ImDrawVert& a, const ImDrawVert& b, const ImDrawVert& c, const PixelRect& clip) const {
    for (const ImDrawVert* v : {&a, &b, &c})
      if (!std::isfinite(v->pos.x) || !std::isfinite(v->pos.y)) return clip;
    return Box(std::min({a.pos.x, b.pos.x, c.pos.x}), std::min({a.pos.y, b.pos.y, c.pos.y}),
               std::max({a.pos.x, b.pos.x, c.pos.x}), std::max({a.pos.y, b.pos.y, c.pos.y}), clip);
  }
};

}  // namespace

DrawDamage::ListSnapshot DrawDamage::Snapshot(const ImDrawData& draw, const ImDrawList& list, const PixelRect& display) {
  const BoxBuilder box{draw.DisplayPos, draw.FramebufferScale};
  ListSnapshot s;
  s.list = &list;
  s.hashes.reserve(static_cast<size_t>(list.IdxBuffer.Size / 3 + list.CmdBuffer.Size));
  s.boxes.reserve(s.hashes.capacity());
  for (const ImDrawCmd& cmd : list.CmdBuffer) {
    const uint64_t state = HashCommandState(cmd);
    const PixelRect clip = Intersect(box.Clip(cmd.ClipRect, display), display);
    if (cmd.UserCallback) {  // stands for its whole clip rectangle; its data's content version says when it changed
      const auto data = reinterpret_cast<uintptr_t>(cmd.UserCallbackData);
      s.hashes.push_back(Mix(Mix(state, data), TextureContentVersion(data)));
      s.boxes.push_back(clip);
      continue;
    }
    const ImDrawIdx* idx = list.IdxBuffer.Data + cmd.IdxOffset;
    const ImDrawVert* vtx = list.VtxBuffer.Data + cmd.VtxOffset;
    for (unsigned int t = 0; t + 2 < cmd.ElemCount; t += 3) {
      const ImDrawVert &a = vtx[idx[t]], &b = vtx[idx[t + 1]], &c = vtx[idx[t + 2]];
      s.hashes.push_back(HashVertex(HashVertex(HashVertex(state, a), b), c));
      s.boxes.push_back(Intersect(box.Triangle(a, b, c, clip), clip));
    }
  }
  return s;
}

void DrawDamage::AddAllBoxes(const ListSnapshot& s, size_t begin, size_t end, DamageRegion& damage) {
  for (size_t i = begin; i < end; ++i) damage.Add(s.boxes[i]);
}

void DrawDamage::Compare(const ListSnapshot& before, const ListSnapshot& after, DamageRegion& damage) {
  const size_t n0 = before.hashes.size(), n1 = after.hashes.size(), n = std::min(n0, n1);
  size_t prefix = 0;
  while (prefix < n && before.hashes[prefix] == after.hashes[prefix]) ++prefix;
  size_t suffix = 0;
  while (suffix < n - prefix && before.hashes[n0 - 1 - suffix] == after.hashes[n1 - 1 - suffix]) ++suffix;
  const size_t end0 = n0 - suffix, end1 = n1 - suffix;
  if (n0 == n1) {  // same count: only the triangles that differ
    for (size_t i = prefix; i < end0; ++i) {
      if (before.hashes[i] == after.hashes[i]) continue;
      damage.Add(before.boxes[i]);
      damage.Add(after.boxes[i]);
    }
  } else {
    AddAllBoxes(before, prefix, end0, damage);
    AddAllBoxes(after, prefix, end1, damage);
  }
}

std::vector<PixelRect> DrawDamage::Update(const ImDrawData& draw) {
  const PixelRect display{0, 0, static_cast<int>(draw.DisplaySize.x * draw.FramebufferScale.x),
                          static_cast<int>(draw.DisplaySize.y * draw.FramebufferScale.y)};
  std::vector<ListSnapshot> current;
  current.reserve(static_cast<size_t>(draw.CmdListsCount));
  for (int i = 0; i < draw.CmdListsCount; ++i) current.push_back(Snapshot(draw, *draw.CmdLists[i], display));

  DamageRegion damage(display, options_.max_rects);
  if (!valid_ || !(display == display_)) {
    damage.AddAll();
  } else {
    // Lists in the same order are compared; from the first difference in the
    // order on (a window raised, a popup opened or closed), every triangle of
    // the later lists counts as changed, in both frames.
    size_t same = 0;
    while (same < previous_.size() && same < current.size() && previous_[same].list == current[same].list) ++same;
    for (size_t i = 0; i < same; ++i) Compare(previous_[i], current[i], damage);
    for (size_t i = same; i < previous_.size(); ++i) AddAllBoxes(previous_[i], 0, previous_[i].boxes.size(), damage);
    for (size_t i = same; i < current.size(); ++i) AddAllBoxes(current[i], 0, current[i].boxes.size(), damage);
  }
  previous_ = std::move(current);
  display_ = display;
  valid_ = true;
  return damage.rects();
}

}  // namespace egonav::ui
