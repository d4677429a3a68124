// The horizontal axis shared by every time plot and the action timeline: one
// visible frame range, so zooming or panning any of them moves all of them.
// Units are frames (fractional while zoomed); it is a view setting, never
// part of the document.
#pragma once

#include <algorithm>
#include <cstdint>

namespace egonav::ui {

struct TimeAxis {
  double begin = 0, end = 1;   // visible range [begin, end), frames
  double limit_end = 1;        // data extent [0, limit_end), frames
  double min_span = 20;        // closest zoom, frames

  double span() const { return end - begin; }
  // Frame x on a strip of `width_px` pixels starting at `x0_px`.
  float ToPixel(double frame, float x0_px, float width_px) const {
    return x0_px + static_cast<float>((frame - begin) / span() * width_px);
  }
  double FromPixel(float x_px, float x0_px, float width_px) const {
    return begin + (x_px - x0_px) / width_px * span();
  }
  void SetLimit(double frames) {
    limit_end = std::max(1.0, frames);
    begin = 0;
    end = limit_end;
  }
  // factor < 1 zooms in around `center` (frames), keeping it under the mouse.
  void Zoom(double center, double factor) {
    double new_span = std::clamp(span() * factor, std::min(min_span, limit_end), limit_end);
    double rel = span() > 0 ? (center - begin) / span() : 0.5;
    begin = center - rel * new_span;
    end = begin + new_span;
    Clamp();
  }
  void Pan(double delta_frames) {
    begin += delta_frames;
    end += delta_frames;
    Clamp();
  }
  // Scrolls so that `frame` is visible (used while playing).
  void Follow(double frame) {
    if (frame < begin || frame >= end) Pan(frame - (begin + 0.1 * span()));
  }
  void Clamp() {
    double s = std::min(span(), limit_end);
    if (begin < 0) begin = 0;
    end = begin + s;
    if (end > limit_end) {
      end = limit_end;
      begin = end - s;
    }
  }
};

}  // namespace egonav::ui
