// egonav studio: lays out the registered panels, the menu bar, status bar,
// keyboard shortcuts, modals (errors, unsaved changes, crash recovery, moved
// video, help) and the in-app file browser. One call per ImGui frame.
//
//   AppState state; StudioApp app(state);
//   host.BeginFrame(input); app.Frame(dt); host.EndFrame();
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ui/panels/panel.h"

namespace egonav::ui {

class AppState;

class StudioApp {
 public:
  explicit StudioApp(AppState& state);
  ~StudioApp();
  // Draws the whole UI for one frame; `dt_s` advances playback.
  void Frame(double dt_s);
  // Draws only the panel titled `title`, filling the display (tests).
  void FramePanelAlone(const std::string& title);
  // The window wants to close: quits now when clean, else asks.
  void RequestClose();
  const std::vector<std::unique_ptr<Panel>>& panels() const { return panels_; }

 private:
  void DrawMenuBar();
  void DrawStatusBar(float y, float w);
  void HandleShortcuts();
  void SaveShortcut();  // Ctrl+S: save, or Save as when the session has no file yet
  void EndHeldDigitPaint(bool now);
  void ExtendHeldDigitPaint();
  void DrawModals();
  void DrawHelp();
  void DrawMessages();
  void DrawFileBrowser();
  void OpenBrowser(const char* purpose);  // the Files window, for browser_purpose_
  // Inside the Timeline window: dragging its title bar moves the split between
  // the video row and the timeline (view.top_share); a double click makes it automatic.
  void DragTimelineTitleBar(float split_y, float top, float body_h);

  AppState& state_;
  std::vector<std::unique_ptr<Panel>> panels_;
  // File browser.
  bool browser_open_ = false;
  std::string browser_purpose_;  // "open" | "process" | "relocate" | "save_as"
  std::filesystem::path browser_dir_;
  std::string browser_name_;
  std::filesystem::path browser_clicked_;  // the entry the last click in the list was on
  int held_digit_ = 0;  // the digit key painting as one undo group (HandleShortcuts), 0 none
  uint64_t held_digit_document_ = 0;  // the AppState::document_serial it paints in
  int64_t held_digit_frame_ = 0;      // the frame it painted last (ExtendHeldDigitPaint)
  std::string export_dir_;  // empty: AppState::DefaultExportDir
  uint64_t export_dir_document_ = 0;  // the document export_dir_ was typed for
  std::string relocate_path_;
  int relocate_shown_serial_ = 0;  // the AppState::relocation attempt the dialog's path shows
  void DrawVideoQuestion();  // "Video not found" / "Not the video processed"
  // ImGui::BeginPopupModal, noting the title drawn (UiGeometry::modal).
  bool BeginModal(const char* title);
  // ImGui::Button in a modal (`width` 0: its label's), noting where it is
  // (UiGeometry::modal_buttons).
  bool ModalButton(const char* label, float width = 0);
  bool dragging_split_ = false;
  float split_grab_y_ = 0;  // where on the title bar the drag began, pixels below its top
};

}  // namespace egonav::ui
