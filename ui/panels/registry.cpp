#include "ui/panels/panel.h"

namespace egonav::ui {

std::vector<std::unique_ptr<Panel>> MakeDefaultPanels() {
  std::vector<std::unique_ptr<Panel>> panels;
  panels.push_back(MakeVideoPanel());
  panels.push_back(MakeTimelinePanel());
  panels.push_back(MakeTrajectoryPanel());
  panels.push_back(MakeParametersPanel());
  panels.push_back(MakeEpisodesPanel());
  panels.push_back(MakeReviewPanel());
  panels.push_back(MakeHistoryPanel());
  return panels;
}

}  // namespace egonav::ui
