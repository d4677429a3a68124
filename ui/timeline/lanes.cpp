#include "ui/timeline/lanes.h"

#include <algorithm>
#include <cmath>
#include <string>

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
  std::string Describe(const AppState& app, int64_t pos) const override {
    if (pos >= static_cast<int64_t>(app.derived.labels.size())) return {};
    const bool manual = app.derived.sources[pos] == dataset::LabelSource::kManual;
    return "final: " + motion::ToString(app.derived.labels[pos]) + (manual ? " (corrected by hand)" : " (automatic)");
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
  std::string Describe(const AppState& app, int64_t pos) const override {
    if (pos >= static_cast<int64_t>(app.derived.sources.size())) return {};
    if (app.derived.sources[pos] != dataset::LabelSource::kManual) return "no correction here (automatic label)";
    return "corrected to " + motion::ToString(app.derived.labels[pos]);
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
  std::string Describe(const AppState& app, int64_t pos) const override {
    const auto& frames = app.doc->session.frames;
    if (pos >= static_cast<int64_t>(frames.size())) return {};
    return "automatic: " + motion::ToString(frames[pos].signals.action);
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
  // The lane's colours are explained here (the legend row holds the actions).
  std::string Describe(const AppState& app, int64_t pos) const override {
    const auto& frames = app.doc->session.frames;
    if (pos >= static_cast<int64_t>(frames.size())) return {};
    // The colours named from the palette the lane is drawn with (this text
    // had named other ones: red, which means backward in the label lanes, for failed).
    std::string legend;
    for (int status = 0; status < 5; ++status)
      legend += std::string(status ? ", " : "") + VoStatusColorName(status) + " " +
                vo::ToString(static_cast<vo::FrameStatus>(status));
    return std::string("VO: ") + vo::ToString(frames[pos].vo.status) + "\n(" + legend + ")";
  }
};

// Frames `span` drawn as a box with its text cut to the box (a short span's
// text had run over the frames after it).
void DrawSpan(ImDrawList* dl, const LaneRect& r, const TimeAxis& axis, int64_t first_frame,
              const dataset::FrameRange& span, uint32_t fill, uint32_t text_colour, const std::string& text) {
  const float w = r.x1 - r.x0;
  const float xa = std::max(r.x0, axis.ToPixel(static_cast<double>(span.begin - first_frame), r.x0, w));
  const float xb = std::min(r.x1, axis.ToPixel(static_cast<double>(span.end - first_frame), r.x0, w));
  if (xb <= xa) return;
  dl->AddRectFilled(ImVec2(xa, r.y0), ImVec2(xb, r.y1), fill);
  dl->AddRect(ImVec2(xa, r.y0), ImVec2(xb, r.y1), IM_COL32(20, 20, 24, 255));  // where one span ends and the next begins
  dl->PushClipRect(ImVec2(xa + 1, r.y0), ImVec2(xb - 1, r.y1), true);
  dl->AddText(ImVec2(xa + 3, r.y0 + (r.y1 - r.y0 - ImGui::GetFontSize()) / 2), text_colour, text.c_str());
  dl->PopClipRect();
}

class EpisodeLane : public TimelineLane {
 public:
  const char* Name() const override { return "episodes"; }
  float Height() const override { return 18.0f; }
  bool dims_outside_episodes() const override { return false; }
  bool moves_episode_edges() const override { return true; }
  void Draw(ImDrawList* dl, const LaneRect& r, const TimeAxis& axis, const AppState& app) const override {
    const int64_t first = app.first_frame();
    size_t i = 0;
    for (const auto& ep : app.doc->session.episodes) {
      const uint32_t fill = i++ == app.view.episode ? IM_COL32(90, 90, 160, 255) : IM_COL32(60, 60, 90, 255);
      DrawSpan(dl, r, axis, first, ep.range, fill, IM_COL32(230, 230, 240, 255), ep.id);
    }
  }
  std::string Describe(const AppState& app, int64_t pos) const override {
    const int64_t frame = app.first_frame() + pos;
    for (const auto& ep : app.doc->session.episodes)
      if (ep.range.Contains(frame))
        return "episode " + ep.id + " (frames " + std::to_string(ep.range.begin) + "-" +
               std::to_string(ep.range.end - 1) + ")\n" +
               (ep.instruction.empty() ? "no instruction" : "\"" + ep.instruction + "\"");
    return "not in any episode (not exported)";
  }
};

class PromptLane : public TimelineLane {
 public:
  const char* Name() const override { return "prompts"; }
  float Height() const override { return 18.0f; }
  bool dims_outside_episodes() const override { return false; }
  void Draw(ImDrawList* dl, const LaneRect& r, const TimeAxis& axis, const AppState& app) const override {
    const int64_t first = app.first_frame();
    for (const auto& ep : app.doc->session.episodes)
      for (const auto& p : ep.prompts)
        DrawSpan(dl, r, axis, first, p.range, IM_COL32(150, 110, 40, 255), IM_COL32(255, 240, 200, 255), p.text);
  }
  std::string Describe(const AppState& app, int64_t pos) const override {
    // The prompt in effect, as exported (dataset::PromptAt: the last span
    // holding the frame, drawn on top); this text had named the first.
    const int64_t frame = app.first_frame() + pos;
    for (const auto& ep : app.doc->session.episodes) {
      const dataset::PromptSpan* shown = nullptr;
      int under = 0;
      for (const auto& p : ep.prompts)
        if (p.range.Contains(frame)) {
          under += shown != nullptr;
          shown = &p;
        }
      if (!shown) continue;
      std::string text = "prompt (" + ep.id + "): \"" + shown->text + "\"";
      if (under > 0)
        text += "\nover " + std::to_string(under) + (under == 1 ? " earlier prompt" : " earlier prompts") +
                " here: the last added is the one exported";
      return text;
    }
    return {};
  }
};

}  // namespace

std::vector<std::unique_ptr<TimelineLane>> MakeDefaultLanes() {
  std::vector<std::unique_ptr<TimelineLane>> lanes;
  lanes.push_back(std::make_unique<FinalLabelLane>());
  lanes.push_back(std::make_unique<CorrectionLane>());
  lanes.push_back(std::make_unique<AutomaticLabelLane>());
  lanes.push_back(std::make_unique<VoStatusLane>());
  lanes.push_back(std::make_unique<EpisodeLane>());
  lanes.push_back(std::make_unique<PromptLane>());
  return lanes;
}

}  // namespace egonav::ui
