#include "ui/timeline/lanes.h"

#include <algorithm>
#include <cmath>

#include <imgui.h>

#include "ui/app/app_state.h"
#include "ui/gfx/palette.h"

namespace egonav::ui {

template <typename ColourOf>
void DrawRuns(ImDrawList* dl, const LaneRect& r, const TimeAxis& axis, int64_t count, ColourOf colour_of) {
  const float w = r.x1 - r.x0;
  const int64_t p0 = std::max<int64_t>(0, static_cast<int64_t>(std::floor(axis.begin)));
  const int64_t p1 = std::min<int64_t>(count, static_cast<int64_t>(std::ceil(axis.end)));
  int64_t run_start = p0;
  while (run_start < p1) {
    const uint32_t c = colour_of(run_start);
    int64_t run_end = run_start + 1;
    while (run_end < p1 && colour_of(run_end) == c) ++run_end;
    if (c != 0) {
      const float xa = std::round(axis.ToPixel(static_cast<double>(run_start), r.x0, w));
      const float xb = std::max(xa + 1.0f, std::round(axis.ToPixel(static_cast<double>(run_end), r.x0, w)));
      dl->AddRectFilled(ImVec2(std::max(xa, r.x0), r.y0), ImVec2(std::min(xb, r.x1), r.y1), c);
    }
    run_start = run_end;
  }
}

namespace {

class FinalLabelLane : public TimelineLane {
 public:
  const char* Name() const override { return "final"; }
  float Height() const override { return 26.0f; }
  bool paintable() const override { return true; }
  void Draw(ImDrawList* dl, const LaneRect& r, const TimeAxis& axis, const AppState& app) const override {
    const auto& labels = app.derived.labels;
    DrawRuns(dl, r, axis, static_cast<int64_t>(labels.size()),
             [&](int64_t p) { return ActionColor(labels[p].Index()); });
  }
};

class CorrectionLane : public TimelineLane {
 public:
  const char* Name() const override { return "manual"; }
  bool paintable() const override { return true; }
  void Draw(ImDrawList* dl, const LaneRect& r, const TimeAxis& axis, const AppState& app) const override {
    const auto& labels = app.derived.labels;
    const auto& sources = app.derived.sources;
    DrawRuns(dl, r, axis, static_cast<int64_t>(sources.size()), [&](int64_t p) -> uint32_t {
      return sources[p] == dataset::LabelSource::kManual ? ActionColor(labels[p].Index()) : 0u;
    });
  }
};

class AutomaticLabelLane : public TimelineLane {
 public:
  const char* Name() const override { return "automatic"; }
  void Draw(ImDrawList* dl, const LaneRect& r, const TimeAxis& axis, const AppState& app) const override {
    const auto& frames = app.doc->session.frames;
    DrawRuns(dl, r, axis, static_cast<int64_t>(frames.size()),
             [&](int64_t p) { return ActionColor(frames[p].signals.action.Index()); });
  }
};

class VoStatusLane : public TimelineLane {
 public:
  const char* Name() const override { return "VO"; }
  float Height() const override { return 10.0f; }
  void Draw(ImDrawList* dl, const LaneRect& r, const TimeAxis& axis, const AppState& app) const override {
    const auto& frames = app.doc->session.frames;
    DrawRuns(dl, r, axis, static_cast<int64_t>(frames.size()),
             [&](int64_t p) { return VoStatusColor(static_cast<int>(frames[p].vo.status)); });
  }
};

class PromptLane : public TimelineLane {
 public:
  const char* Name() const override { return "episodes"; }
  float Height() const override { return 20.0f; }
  void Draw(ImDrawList* dl, const LaneRect& r, const TimeAxis& axis, const AppState& app) const override {
    const float w = r.x1 - r.x0;
    const int64_t first = app.first_frame();
    const float mid = (r.y0 + r.y1) / 2;
    dl->PushClipRect(ImVec2(r.x0, r.y0), ImVec2(r.x1, r.y1), true);
    size_t i = 0;
    for (const auto& ep : app.doc->session.episodes) {
      const float xa = axis.ToPixel(static_cast<double>(ep.range.begin - first), r.x0, w);
      const float xb = axis.ToPixel(static_cast<double>(ep.range.end - first), r.x0, w);
      const uint32_t c = i == app.view.episode ? IM_COL32(90, 90, 160, 255) : IM_COL32(60, 60, 90, 255);
      dl->AddRectFilled(ImVec2(xa, r.y0), ImVec2(xb, mid), c);
      dl->AddText(ImVec2(xa + 3, r.y0 - 2), IM_COL32(230, 230, 240, 255), ep.id.c_str());
      for (const auto& p : ep.prompts) {
        const float pa = axis.ToPixel(static_cast<double>(p.range.begin - first), r.x0, w);
        const float pb = axis.ToPixel(static_cast<double>(p.range.end - first), r.x0, w);
        dl->AddRectFilled(ImVec2(pa, mid + 1), ImVec2(pb, r.y1), IM_COL32(150, 110, 40, 255));
        dl->AddText(ImVec2(pa + 3, mid - 2), IM_COL32(255, 240, 200, 255), p.text.c_str());
      }
      ++i;
    }
    dl->PopClipRect();
  }
};

}  // namespace

std::vector<std::unique_ptr<TimelineLane>> MakeDefaultLanes() {
  std::vector<std::unique_ptr<TimelineLane>> lanes;
  lanes.push_back(std::make_unique<FinalLabelLane>());
  lanes.push_back(std::make_unique<CorrectionLane>());
  lanes.push_back(std::make_unique<AutomaticLabelLane>());
  lanes.push_back(std::make_unique<VoStatusLane>());
  lanes.push_back(std::make_unique<PromptLane>());
  return lanes;
}

}  // namespace egonav::ui
