// Panels: small classes with a Title() and Draw(AppState&), registered in one
// list (MakeDefaultPanels). The app gives each a window in its slot of the
// layout; tests draw one panel alone.
#pragma once

#include <memory>
#include <vector>

namespace egonav::ui {

class AppState;
struct ViewState;

enum class PanelSlot { kVideo, kSide, kBottom };

class Panel {
 public:
  virtual ~Panel() = default;
  virtual const char* Title() const = 0;
  virtual PanelSlot Slot() const = 0;
  virtual void Draw(AppState& app) = 0;
  // Called once per UI frame after the panels were drawn, whether or not this
  // one was (a side tab in the back): what an edit begun here must end.
  virtual void AfterFrame(AppState& /*app*/) {}
};

// Video, transport + signals + action strip, and the side tabs (trajectory,
// parameters, episodes, review, history), in drawing order.
std::vector<std::unique_ptr<Panel>> MakeDefaultPanels();

// Individual panels, for tests and custom layouts.
std::unique_ptr<Panel> MakeVideoPanel();
std::unique_ptr<Panel> MakeTimelinePanel();  // transport, signal plots, action strip
std::unique_ptr<Panel> MakeTrajectoryPanel();
std::unique_ptr<Panel> MakeParametersPanel();
std::unique_ptr<Panel> MakeEpisodesPanel();
std::unique_ptr<Panel> MakeReviewPanel();
std::unique_ptr<Panel> MakeHistoryPanel();

// Moves through the review queue (dir = +1 next, -1 previous) and selects the span.
void ReviewJump(AppState& app, int dir);

// Every video overlay layer (keypoints, matches, outliers, horizon, VO info) on or off.
void SetAllOverlays(ViewState& view, bool on);
// O: all layers off, remembering which were on; again: those back on (all, when none was remembered).
void ToggleAllOverlays(ViewState& view);

}  // namespace egonav::ui
