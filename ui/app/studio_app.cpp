#include "ui/app/studio_app.h"

#include <algorithm>
#include <cstdio>

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_stdlib.h>

#include "core/pipeline/export.h"
#include "core/pipeline/export_manifest.h"
#include "ui/app/app_state.h"
#include "ui/commands/session_commands.h"
#include "ui/gfx/theme.h"
#include "ui/panels/layout.h"

namespace egonav::ui {

namespace fs = std::filesystem;

namespace {

constexpr ImGuiWindowFlags kPanelFlags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                                         ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoBringToFrontOnFocus;

// Numpad layout: 7 8 9 forward left/straight/right, 4 5 6 stop, 1 2 3 backward.
int ActionForDigit(int digit) {
  static const int kMap[10] = {-1, 6, 7, 8, 3, 4, 5, 0, 1, 2};
  return digit >= 1 && digit <= 9 ? kMap[digit] : -1;
}

// The help overlay: key, what it does. A table: spaces had aligned a
// proportional font raggedly.
struct HelpRow {
  const char* keys;
  const char* action;
};
const HelpRow kHelp[] = {
    {"Space", "play / pause"},
    {"Left / Right", "previous / next frame (Shift: 10 frames)"},
    {"Home / End", "first / last frame"},
    {"7 8 9 (keypad or top row)", "label forward left / straight / right"},
    {"4 5 6", "label stop left / straight / right"},
    {"1 2 3", "label backward left / straight / right"},
    {"", "(on the selection, else the current frame; also sets the brush)"},
    {"", "(held while playing or stepping: every frame passed)"},
    {"Delete or Backspace", "clear corrections (selection or frame) back to automatic"},
    {"B / V / S", "paint tool / scrub tool / select tool"},
    {"Paint tool: drag on final or manual", "paint the brush's action over the frames dragged"},
    {"Click a legend entry", "choose the brush's action"},
    {"Shift+drag", "select a range on the strip"},
    {"Drag an edge in the episodes lane", "move it (a split's boundary moves for both episodes)"},
    {"Wheel, right- or middle-drag", "zoom, pan the time axis (plots and strip together)"},
    {"Drag the Timeline's title bar", "more or less height for the video (double-click: automatic)"},
    {"Hover a lane", "what it shows there (the VO lane's colours)"},
    {"N / P", "next / previous item of the review queue"},
    {"Page Down / Page Up", "next / previous episode (to its first frame)"},
    {"[ / ]", "slower / faster playback (0.25x to 4x)"},
    {"O", "video overlays all off / the ones that were on back on"},
    {"Escape", "clear the selection; cancel an edge drag"},
    {"Ctrl+Z, Ctrl+Y", "undo, redo (Ctrl+Shift+Z redo)"},
    {"Ctrl+S, Ctrl+O, Ctrl+Q", "save, open, quit (asks first with unsaved changes)"},
    {"Export menu", "ALOHA HDF5, image folder, TUM or all, into the folder given (default: beside the session)"},
    {"Ctrl+= / Ctrl+- / Ctrl+0", "larger / smaller / 100 % UI (also keypad + / -; View > UI size; kept)"},
    {"F1 or ?", "this help"},
};

// The sizes View > UI size offers, and Ctrl+= / Ctrl+- steps through.
constexpr float kUiScaleSteps[] = {0.75f, 1.0f, 1.25f, 1.5f, 1.75f, 2.0f, 2.5f, 3.0f};

// The step after `scale` in `direction` (+1 larger, -1 smaller), from any
// scale (1.1 given by --ui-scale); `scale` itself past the last step that way
// (Ctrl+- at --ui-scale 0.5 had jumped up to 0.75).
float NextUiScale(float scale, int direction) {
  if (direction > 0) {
    for (const float step : kUiScaleSteps)
      if (step > scale + 1e-3f) return step;
    return scale;
  }
  for (auto it = std::rbegin(kUiScaleSteps); it != std::rend(kUiScaleSteps); ++it)
    if (*it < scale - 1e-3f) return *it;
  return scale;
}

}  // namespace

StudioApp::StudioApp(AppState& state) : state_(state), panels_(MakeDefaultPanels()) {
  std::error_code ec;
  browser_dir_ = fs::current_path(ec);
}

StudioApp::~StudioApp() = default;

void StudioApp::RequestClose() {
  state_.CommitPendingEdit();  // text being typed is an unsaved change too
  if (state_.doc && state_.doc->dirty()) {
    state_.confirm_close = true;
  } else {
    if (state_.doc) state_.doc->DropStaleAutosave();
    state_.quit = true;
  }
}

void StudioApp::Frame(double dt_s) {
  state_.awaiting_background = false;  // the panels set it again while they wait for a cache
  state_.PollJobs();
  state_.Tick(dt_s);
  state_.Refresh();
  HandleShortcuts();
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  DrawMenuBar();
  const float top = ImGui::GetFrameHeight(), status_h = ImGui::GetFontSize() + Px(12);
  const float split_x = std::floor(display.x * 0.62f);
  // The timeline needs its strip, legend and two readable plots (about 26 text
  // lines); in a small window (1280x720) the video gives way to it, down to a
  // third of the height (at 800x640 its toolbar takes two rows).
  const float body_h = display.y - top - status_h, timeline_min_h = 26 * ImGui::GetFontSize();
  // What the timeline takes at the least (smallest plots, no thumbnails),
  // measured in the last frame, with its title bar and padding; 0 before.
  const float content_h = state_.geometry.timeline_min_content_h;
  const float least_h =
      content_h > 0 ? content_h + ImGui::GetFrameHeight() + 2 * ImGui::GetStyle().WindowPadding.y : 0.0f;
  float split_y =
      std::floor(std::max(top + body_h * 0.34f, std::min(top + body_h * 0.52f, display.y - status_h - timeline_min_h)));
  // Too short for that (1366x768 at 125 %): the timeline gets what it takes
  // with the smallest plots and no thumbnails (measured in the last frame),
  // while the video keeps a quarter; its legend had been cut off, and the
  // video given 45 %. Shorter still (640x480, 1280x420): it scrolls anyway,
  // so the picture gets a usable share rather than a strip.
  if (display.y - status_h - split_y < timeline_min_h) {
    const float at_least_split = display.y - status_h - least_h - Px(2);
    split_y = least_h > 0 && at_least_split >= top + body_h * 0.25f ? std::floor(at_least_split)
                                                                       : std::floor(top + body_h * 0.45f);
  }
  if (state_.view.top_share > 0) {
    // Where the user put it, keeping the video's toolbar and a picture above
    // and the timeline's title and transport row below.
    const float row = ImGui::GetFrameHeightWithSpacing();
    split_y = std::floor(std::clamp(top + body_h * state_.view.top_share, top + 5 * row,
                                    std::max(top + 5 * row, display.y - status_h - 3 * row)));
  }
  // Video.
  for (auto& p : panels_) {
    if (p->Slot() != PanelSlot::kVideo) continue;
    ImGui::SetNextWindowPos(ImVec2(0, top));
    ImGui::SetNextWindowSize(ImVec2(split_x, split_y - top));
    if (ImGui::Begin(p->Title(), nullptr, kPanelFlags)) p->Draw(state_);
    ImGui::End();
  }
  // Side tabs.
  ImGui::SetNextWindowPos(ImVec2(split_x, top));
  ImGui::SetNextWindowSize(ImVec2(display.x - split_x, split_y - top));
  if (ImGui::Begin("Inspector", nullptr, kPanelFlags | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar)) {
    // Tabs that do not fit keep their names and scroll, with a list of all
    // (ImGui's default shrinks them to "Tra... Par...").
    const ImGuiStyle& style = ImGui::GetStyle();
    float tabs_w = 0;
    for (auto& p : panels_)
      if (p->Slot() == PanelSlot::kSide)
        tabs_w += ImGui::CalcTextSize(p->Title()).x + 2 * style.FramePadding.x + style.ItemInnerSpacing.x;
    const ImGuiTabBarFlags fitting = tabs_w > ImGui::GetContentRegionAvail().x
                                         ? ImGuiTabBarFlags_FittingPolicyScroll | ImGuiTabBarFlags_TabListPopupButton
                                         : ImGuiTabBarFlags_None;
    if (ImGui::BeginTabBar("side", fitting)) {
      for (auto& p : panels_) {
        if (p->Slot() != PanelSlot::kSide) continue;
        const bool bring = state_.view.side_tab == p->Title();
        if (ImGui::BeginTabItem(p->Title(), nullptr, bring ? ImGuiTabItemFlags_SetSelected : 0)) {
          // The tab's content scrolls under the tab bar, which stays (it had
          // scrolled away with a long episode list, and clicks meant for a tab hit a row).
          ImGui::PushStyleColor(ImGuiCol_ChildBg, ImVec4(0, 0, 0, 0));  // the panel's own background
          ImGui::BeginChild("tab content");
          ImGui::PopStyleColor();
          p->Draw(state_);
          ImGui::EndChild();
          ImGui::EndTabItem();
        }
      }
      ImGui::EndTabBar();
    }
    state_.view.side_tab.clear();
  }
  ImGui::End();
  // Bottom.
  for (auto& p : panels_) {
    if (p->Slot() != PanelSlot::kBottom) continue;
    ImGui::SetNextWindowPos(ImVec2(0, split_y));
    const float timeline_h = display.y - split_y - status_h;
    ImGui::SetNextWindowSize(ImVec2(display.x, timeline_h));
    // Sized to fit; in a window too small for it (800x600) it scrolls rather
    // than cutting off the strip's last lanes and legend, by its scrollbar:
    // the wheel zooms the time axis (it had scrolled the panel too, at once).
    const bool has_room = timeline_h >= timeline_min_h || (least_h > 0 && timeline_h >= least_h);
    const ImGuiWindowFlags fits = has_room ? ImGuiWindowFlags_NoScrollbar : ImGuiWindowFlags_NoScrollWithMouse;
    if (ImGui::Begin(p->Title(), nullptr, kPanelFlags | fits)) p->Draw(state_);
    state_.geometry.timeline_y0 = split_y;
    DragTimelineTitleBar(split_y, top, body_h);
    ImGui::End();
  }
  DrawStatusBar(display.y - status_h, display.x);
  DrawFileBrowser();
  DrawModals();
  if (state_.view.show_help) DrawHelp();
  if (state_.view.show_messages) DrawMessages();
  for (auto& p : panels_) p->AfterFrame(state_);
}

void StudioApp::DragTimelineTitleBar(float split_y, float top, float body_h) {
  const ImGuiIO& io = ImGui::GetIO();
  const bool over_bar = ImGui::IsWindowHovered() && io.MousePos.y >= split_y &&
                        io.MousePos.y < split_y + ImGui::GetFrameHeight();
  if (over_bar && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
    state_.view.top_share = 0;
    dragging_split_ = false;
    return;
  }
  if (over_bar && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    dragging_split_ = true;
    split_grab_y_ = io.MousePos.y - split_y;
  }
  if (dragging_split_ && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) dragging_split_ = false;
  if (over_bar || dragging_split_) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeNS);
  if (dragging_split_ && body_h > 0)
    state_.view.top_share = std::max(0.01f, (io.MousePos.y - split_grab_y_ - top) / body_h);
}

void StudioApp::FramePanelAlone(const std::string& title) {
  state_.Refresh();
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  for (auto& p : panels_) {
    if (title != p->Title()) continue;
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(display);
    if (ImGui::Begin(p->Title(), nullptr, kPanelFlags)) p->Draw(state_);
    ImGui::End();
  }
  for (auto& p : panels_) p->AfterFrame(state_);
}

void StudioApp::DrawMenuBar() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    auto browse = [&](const char* purpose) { OpenBrowser(purpose); };
    if (ImGui::MenuItem("Open session...", "Ctrl+O")) browse("open");
    if (ImGui::MenuItem("Process video...")) browse("process");
    // After "Work without video" or "Keep this file": the question again.
    const bool missing = state_.doc && !state_.frames && VideoMissing(state_.doc->session);
    if (ImGui::MenuItem("Locate video...", nullptr, false, missing || !state_.video_other_file.empty())) {
      state_.video_missing = missing;
      state_.video_other_file_kept = false;
    }
    if (ImGui::BeginMenu("Recent", !state_.recent_files.empty())) {
      for (const auto& r : state_.recent_files)
        if (ImGui::MenuItem(r.c_str())) state_.OpenSessionAsking(r);
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Save", "Ctrl+S", false, state_.doc.has_value())) {
      try {
        state_.Save();
      } catch (const std::exception& e) {
        state_.ShowError(e.what());
      }
    }
    if (ImGui::MenuItem("Save as...", nullptr, false, state_.doc.has_value())) browse("save_as");
    ImGui::Separator();
    if (ImGui::MenuItem("Quit")) RequestClose();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    const bool has = state_.doc.has_value();
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, has && state_.doc->undo.CanUndo())) state_.Undo();
    if (ImGui::MenuItem("Redo", "Ctrl+Y", false, has && state_.doc->undo.CanRedo())) state_.Redo();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Export", state_.doc.has_value() && !state_.job.running())) {
    // A folder typed for one session is not the next one's default (its
    // export had gone into the session before's folder).
    if (export_dir_document_ != state_.document_serial) {
      export_dir_.clear();
      export_dir_document_ = state_.document_serial;
    }
    ImGui::SetNextItemWidth(Px(200));
    const std::string default_dir = state_.DefaultExportDir().string();
    ImGui::InputTextWithHint("directory", default_dir.c_str(), &export_dir_);
    const fs::path target = export_dir_.empty() ? fs::path(default_dir) : fs::path(export_dir_);
    // The whole folder it will write, which the field's hint shows only the start of.
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + Px(400));
    ImGui::TextDisabled("into %s", fs::absolute(target).lexically_normal().c_str());
    ImGui::PopTextWrapPos();
    auto run = [&](const char* format) { state_.RequestExport(format, target); };
    if (ImGui::MenuItem("ALOHA HDF5 episodes")) run("aloha");
    if (ImGui::MenuItem("Image folder + actions CSV")) run("folder");
    if (ImGui::MenuItem("TUM trajectories (VO poses)")) run("tum");
    if (ImGui::MenuItem("All three")) run("all");
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    // Disabled until the video's scrub proxy exists (the status bar shows its progress).
    ImGui::MenuItem("Play from the scrub proxy (lighter)", nullptr, &state_.view.play_from_proxy,
                    state_.proxy_frames != nullptr);
    ImGui::MenuItem("Messages", nullptr, &state_.view.show_messages);
    if (ImGui::BeginMenu("UI size")) {
      for (const float step : kUiScaleSteps) {
        char label[16];
        std::snprintf(label, sizeof label, "%.0f %%", 100 * step);
        if (ImGui::MenuItem(label, step == 1.0f ? "Ctrl+0" : nullptr, std::abs(state_.ui_scale - step) < 1e-3f))
          state_.SetUiScale(step);
      }
      ImGui::Separator();
      if (ImGui::MenuItem("Larger", "Ctrl+=")) state_.SetUiScale(NextUiScale(state_.ui_scale, +1));
      if (ImGui::MenuItem("Smaller", "Ctrl+-")) state_.SetUiScale(NextUiScale(state_.ui_scale, -1));
      ImGui::EndMenu();
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    if (ImGui::MenuItem("Keyboard shortcuts", "F1")) state_.view.show_help = true;
    ImGui::EndMenu();
  }
  if (state_.doc) {
    ImGui::TextDisabled("  %s%s", state_.doc->path.empty() ? "(unsaved)" : state_.doc->path.filename().c_str(),
                        state_.doc->dirty() ? " *" : "");
  }
  ImGui::EndMainMenuBar();
}

namespace {
// `text` in one line of at most `max_width` pixels: cut with "..." when longer,
// the whole text in a tooltip then, wrapped (one line had run off the window).
// True when clicked.
bool TextCutToWidth(const std::string& text, float max_width, const ImVec4& colour, const char* click_hint = nullptr) {
  const std::string shown = CutToWidth(text, max_width);
  const bool cut = shown != text;
  ImGui::TextColored(colour, "%s", shown.c_str());
  if (cut && ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(std::min(ImGui::GetIO().DisplaySize.x * 0.6f, Px(640)));
    ImGui::TextUnformatted(text.c_str());
    if (click_hint) ImGui::TextDisabled("%s", click_hint);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
  return ImGui::IsItemClicked();
}

// A log line's colour: errors red, warnings amber, the rest plain.
ImVec4 MessageColour(const std::string& message) {
  if (message.rfind("error", 0) == 0) return ImVec4(1, 0.45f, 0.4f, 1);
  if (message.rfind("warning", 0) == 0) return ImVec4(1, 0.78f, 0.35f, 1);
  return ImVec4(0.75f, 0.78f, 0.82f, 1);
}
}  // namespace

// Every message of the session (errors, warnings, what finished), newest
// first and wrapped: the status bar shows only the last one, cut to its width.
void StudioApp::DrawMessages() {
  const ImVec2 d = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowSize(ImVec2(std::min(d.x * 0.6f, Px(760)), std::min(d.y * 0.5f, Px(420))), ImGuiCond_Appearing);
  ImGui::SetNextWindowPos(ImVec2(d.x / 2, d.y / 2), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::Begin("Messages", &state_.view.show_messages, ImGuiWindowFlags_NoCollapse)) {
    if (ImGui::SmallButton("Copy all")) {
      std::string all;
      for (const std::string& m : state_.log) all += m + "\n";
      ImGui::SetClipboardText(all.c_str());
    }
    ImGui::SameLine();
    if (ImGui::SmallButton("Clear")) state_.log.clear();
    ImGui::Separator();
    ImGui::BeginChild("messages");
    if (state_.log.empty()) ImGui::TextDisabled("No messages yet.");
    ImGui::PushTextWrapPos(0);
    for (auto it = state_.log.rbegin(); it != state_.log.rend(); ++it) {
      ImGui::PushStyleColor(ImGuiCol_Text, MessageColour(*it));
      ImGui::TextUnformatted(it->c_str());
      ImGui::PopStyleColor();
    }
    ImGui::PopTextWrapPos();
    ImGui::EndChild();
  }
  ImGui::End();
}

void StudioApp::DrawStatusBar(float y, float w) {
  ImGui::SetNextWindowPos(ImVec2(0, y));
  ImGui::SetNextWindowSize(ImVec2(w, ImGui::GetIO().DisplaySize.y - y));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(Px(8), Px(3)));
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.09f, 0.10f, 0.11f, 1));
  ImGui::Begin("##status", nullptr, kPanelFlags | ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoScrollbar);
  const JobSnapshot job = state_.job.Snapshot();
  if (job.running) {
    char overlay[160];
    std::snprintf(overlay, sizeof(overlay), "%s: %s %lld/%lld (%.0f %%)", job.name.c_str(), job.stage.c_str(),
                  static_cast<long long>(job.done), static_cast<long long>(job.total), 100 * job.fraction());
    ImGui::ProgressBar(static_cast<float>(job.fraction()), ImVec2(w * 0.35f, ImGui::GetFontSize() + 4), overlay);
    ImGui::SameLine();
    if (ImGui::SmallButton("Cancel")) state_.job.Cancel();
    ImGui::SameLine();
  }
  // Right side: position, label source, caches, document state. Measured
  // first: the message on the left is cut to the room left of it.
  char right[320] = "", details[160] = "";
  if (state_.doc) {
    const auto& s = state_.doc->session;
    const int64_t pos = state_.Position(state_.view.frame);
    const char* status = pos < static_cast<int64_t>(s.frames.size()) ? vo::ToString(s.frames[pos].vo.status) : "-";
    // The video's state in a curator's words; the decoder's counters are in
    // the tooltip, for whoever is chasing a slow seek.
    std::string video = state_.frames ? "video" : "no video";
    if (const JobSnapshot proxy = state_.proxy_job.Snapshot(); proxy.running)
      video += (proxy.stage == "proxy" ? ", making scrub proxy " : ", making keyframe previews ") +
               std::to_string(static_cast<int>(100 * proxy.fraction())) + " %";
    else if (state_.proxy_frames)
      video += ", scrub proxy";
    std::snprintf(right, sizeof(right), "frame %lld / %lld   %.2f s   VO %s   |   %s   |   %s",
                  static_cast<long long>(state_.view.frame), static_cast<long long>(state_.first_frame() + state_.frame_count() - 1),
                  pos / state_.fps(), status, video.c_str(), state_.doc->SaveState());
    if (state_.frames) {
      const FrameCacheStats st = state_.frames->Stats();
      std::snprintf(details, sizeof(details), "frames decoded %lld, seeks %lld\noverlays drawn with %s",
                    static_cast<long long>(st.decoded), static_cast<long long>(st.seeks),
                    state_.geometry.video_on_gpu ? "GLSL shaders" : "ImDrawList");
    }
  }
  // In a narrow window the details give way to the message (an error had
  // been cut to "erro..."): the short form, then nothing on the right.
  const bool is_error = !state_.log.empty() && state_.log.back().rfind("error", 0) == 0;
  const float left_x = ImGui::GetCursorPosX(), min_left = is_error ? w * 0.7f : std::min(Px(280), w * 0.45f);
  if (right[0] && left_x + min_left + ImGui::CalcTextSize(right).x + Px(32) > w && state_.doc)
    std::snprintf(right, sizeof(right), "frame %lld   %s", static_cast<long long>(state_.view.frame),
                  state_.doc->SaveState());
  if (right[0] && left_x + min_left + ImGui::CalcTextSize(right).x + Px(32) > w) right[0] = 0;
  const float right_w = right[0] ? ImGui::CalcTextSize(right).x : 0.0f;
  const float left_room = std::max(Px(40), w - right_w - Px(32) - left_x);
  if (!state_.log.empty()) {
    if (TextCutToWidth(state_.log.back(), left_room, MessageColour(state_.log.back()), "click: all messages"))
      state_.view.show_messages = !state_.view.show_messages;
  } else if (!state_.doc) {
    ImGui::TextDisabled("Ready. Open a session (Ctrl+O) or drop a video to process it. F1: shortcuts.");
  } else {
    const auto& src = state_.doc->session.source;
    char line[640];
    std::snprintf(line, sizeof(line), "%s   %dx%d   %.2f fps   %lld frames   F1: shortcuts", src.path.c_str(), src.width,
                  src.height, src.fps, static_cast<long long>(state_.frame_count()));
    TextCutToWidth(line, left_room, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  }
  if (right[0]) {
    ImGui::SameLine();  // then right-aligned, never over the message (nor the Cancel button)
    ImGui::SetCursorPosX(std::max(ImGui::GetCursorPosX() + Px(20), w - right_w - Px(12)));
    ImGui::TextDisabled("%s", right);
    if (details[0] && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", details);
  }
  ImGui::End();
  ImGui::PopStyleColor();
  ImGui::PopStyleVar();
}

void StudioApp::SaveShortcut() {
  if (!state_.doc) return;
  try {
    if (state_.doc->path.empty()) {
      OpenBrowser("save_as");
    } else {
      state_.Save();
    }
  } catch (const std::exception& e) {
    state_.ShowError(e.what());
  }
}

void StudioApp::HandleShortcuts() {
  ImGuiIO& io = ImGui::GetIO();
  // Nothing acts on the session behind a dialog (the Files window, a modal,
  // an open menu): a digit typed there had painted labels.
  if (browser_open_ || ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel)) {
    EndHeldDigitPaint(true);
    if (browser_open_ && !io.WantTextInput && ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) browser_open_ = false;
    return;
  }
  EndHeldDigitPaint(io.WantTextInput || io.KeyCtrl);
  // Ctrl+S and Ctrl+Q also while typing: the edit is committed first
  // (AppState::Save; quitting asks about it, as the window's close button does).
  const bool save_key = io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_S, false);
  const bool quit_key = io.KeyCtrl && ImGui::IsKeyPressed(GLFW_KEY_Q, false);
  if (io.WantTextInput && !save_key && !quit_key) return;
  auto pressed = [](int key) { return ImGui::IsKeyPressed(key, true); };
  if (io.KeyCtrl) {
    if (io.WantTextInput) {
      save_key ? SaveShortcut() : RequestClose();
      return;
    }
    if (pressed(GLFW_KEY_EQUAL) || pressed(GLFW_KEY_KP_ADD)) state_.SetUiScale(NextUiScale(state_.ui_scale, +1));
    if (pressed(GLFW_KEY_MINUS) || pressed(GLFW_KEY_KP_SUBTRACT))
      state_.SetUiScale(NextUiScale(state_.ui_scale, -1));
    if (ImGui::IsKeyPressed(GLFW_KEY_0, false) || ImGui::IsKeyPressed(GLFW_KEY_KP_0, false)) state_.SetUiScale(1.0f);
    if (pressed(GLFW_KEY_Z)) io.KeyShift ? state_.Redo() : state_.Undo();
    if (pressed(GLFW_KEY_Y)) state_.Redo();
    if (ImGui::IsKeyPressed(GLFW_KEY_S, false)) SaveShortcut();
    if (ImGui::IsKeyPressed(GLFW_KEY_O, false)) {
      OpenBrowser("open");
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_Q, false)) RequestClose();
    return;
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_F1, false) || (io.KeyShift && ImGui::IsKeyPressed(GLFW_KEY_SLASH, false)))
    state_.view.show_help = !state_.view.show_help;
  if (!state_.doc) return;
  ViewState& v = state_.view;
  const int64_t step = io.KeyShift ? 10 : 1;
  if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) v.playing = !v.playing;
  if (pressed(GLFW_KEY_LEFT)) state_.Step(-step);
  if (pressed(GLFW_KEY_RIGHT)) state_.Step(step);
  if (pressed(GLFW_KEY_HOME)) state_.SetFrame(state_.first_frame());
  if (pressed(GLFW_KEY_END)) state_.SetFrame(state_.first_frame() + state_.frame_count() - 1);
  if (ImGui::IsKeyPressed(GLFW_KEY_B, false)) v.tool = Tool::kPaint;
  if (ImGui::IsKeyPressed(GLFW_KEY_V, false)) v.tool = Tool::kScrub;
  if (ImGui::IsKeyPressed(GLFW_KEY_S, false)) v.tool = Tool::kSelect;
  if (ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) v.selection.reset();
  if (ImGui::IsKeyPressed(GLFW_KEY_N, false)) ReviewJump(state_, +1);
  if (ImGui::IsKeyPressed(GLFW_KEY_P, false)) ReviewJump(state_, -1);
  if (ImGui::IsKeyPressed(GLFW_KEY_PAGE_DOWN, false)) state_.StepEpisode(+1);
  if (ImGui::IsKeyPressed(GLFW_KEY_PAGE_UP, false)) state_.StepEpisode(-1);
  if (pressed(GLFW_KEY_LEFT_BRACKET)) v.speed = NextPlaybackSpeed(v.speed, -1);
  if (pressed(GLFW_KEY_RIGHT_BRACKET)) v.speed = NextPlaybackSpeed(v.speed, +1);
  if (ImGui::IsKeyPressed(GLFW_KEY_O, false)) ToggleAllOverlays(v);
  const dataset::FrameRange target = v.selection ? *v.selection : dataset::FrameRange{v.frame, v.frame + 1};
  ExtendHeldDigitPaint();  // before a repeat paints this frame alone
  for (int d = 1; d <= 9; ++d) {
    if (!pressed(GLFW_KEY_0 + d) && !pressed(GLFW_KEY_KP_0 + d)) continue;
    const int a = ActionForDigit(d);
    v.paint_action = a;
    if (ImGui::IsKeyPressed(GLFW_KEY_0 + d, false) || ImGui::IsKeyPressed(GLFW_KEY_KP_0 + d, false)) {
      EndHeldDigitPaint(true);  // another digit while one was held
      state_.doc->undo.BeginGroup("paint " + motion::ToString(motion::Action::FromIndex(a)));
      held_digit_ = d;
      held_digit_document_ = state_.document_serial;
    }
    state_.PaintFrames(target, a);
    held_digit_frame_ = v.frame;
  }
  if (ImGui::IsKeyPressed(GLFW_KEY_DELETE, false) || ImGui::IsKeyPressed(GLFW_KEY_BACKSPACE, false))
    state_.ClearFrames(target);
}

// Holding a digit while playing (or stepping) labels every frame the playhead
// passes: from the frame painted last to this one, one correction and one
// undo step. Key repeats alone come every 50 ms, several frames apart while
// playing, and had left a comb of one-frame corrections. A jump (a click on
// the timeline) starts afresh at the new frame rather than paint the frames
// jumped over.
void StudioApp::ExtendHeldDigitPaint() {
  ViewState& v = state_.view;
  if (held_digit_ == 0 || v.selection || !state_.doc || state_.document_serial != held_digit_document_) return;
  if (!ImGui::IsKeyDown(GLFW_KEY_0 + held_digit_) && !ImGui::IsKeyDown(GLFW_KEY_KP_0 + held_digit_)) return;
  if (v.frame == held_digit_frame_) return;
  constexpr int64_t kLongestStepFrames = 10;  // Shift+arrow
  // Playback went on from the frame painted last to this one: at 4x on a slow
  // UI frame, more than a step. Anything else farther is a jump.
  const bool played_on = v.played_from == held_digit_frame_ && v.played_to == v.frame;
  const bool passed = played_on || std::abs(v.frame - held_digit_frame_) <= kLongestStepFrames;
  const int64_t from = passed ? std::min(v.frame, held_digit_frame_) : v.frame;
  const int64_t to = passed ? std::max(v.frame, held_digit_frame_) : v.frame;
  state_.PaintFrames({from, to + 1}, ActionForDigit(held_digit_));
  held_digit_frame_ = v.frame;
}

// A digit held down paints as one edit, ended when the key is let go (or
// `now`): its auto-repeat, and while playing each new frame, had made an undo
// step and a correction per repeat.
void StudioApp::EndHeldDigitPaint(bool now) {
  if (held_digit_ == 0) return;
  const bool down = ImGui::IsKeyDown(GLFW_KEY_0 + held_digit_) || ImGui::IsKeyDown(GLFW_KEY_KP_0 + held_digit_);
  if (down && !now) return;
  if (state_.doc && state_.document_serial == held_digit_document_ && state_.doc->undo.InGroup())
    state_.doc->undo.EndGroup();
  held_digit_ = 0;
}

bool StudioApp::BeginModal(const char* title) {
  if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return false;
  state_.geometry.modal = title;
  return true;
}

bool StudioApp::ModalButton(const char* label, float width) {
  const bool pressed = ImGui::Button(label, ImVec2(width, 0));
  state_.geometry.modal_buttons[label] = LastItemCentre();
  return pressed;
}

void StudioApp::DrawModals() {
  state_.geometry.modal.clear();
  state_.geometry.modal_buttons.clear();
  if (!state_.export_to_confirm.format.empty()) ImGui::OpenPopup("Replace the earlier export?");
  if (BeginModal("Replace the earlier export?")) {
    ImGui::PushTextWrapPos(std::min(ImGui::GetIO().DisplaySize.x - Px(48), Px(560)));
    ImGui::TextWrapped("%s holds an earlier export. Replace it? (Its files of episodes this session no longer has "
                       "are removed; files it did not write stay.)",
                       fs::absolute(state_.export_to_confirm.out_dir).lexically_normal().c_str());
    ImGui::PopTextWrapPos();
    const bool replace = ModalButton("Replace");
    ImGui::SameLine();
    if (replace || ModalButton("Cancel") || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) {
      state_.ConfirmExport(replace);
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (!state_.error_message.empty()) ImGui::OpenPopup("Error");
  if (BeginModal("Error")) {
    ImGui::PushTextWrapPos(Px(600));
    ImGui::TextUnformatted(state_.error_message.c_str());
    ImGui::PopTextWrapPos();
    if (ModalButton("OK", Px(120))) {
      state_.error_message.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (state_.confirm_close) ImGui::OpenPopup("Unsaved changes");
  if (BeginModal("Unsaved changes")) {
    ImGui::Text("The session has unsaved changes.");
    if (ModalButton("Save and quit")) {
      try {
        state_.Save();
        state_.quit = true;
      } catch (const std::exception& e) {
        state_.ShowError(e.what());
      }
      state_.confirm_close = false;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ModalButton("Discard")) {
      state_.DiscardChanges();
      state_.quit = true;
      state_.confirm_close = false;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    // Escape answers Cancel, as in the other questions: nothing is lost.
    if (ModalButton("Cancel") || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) {
      state_.confirm_close = false;
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  // Another session for one with unsaved changes: the same question, before it replaces it.
  if (state_.pending_replace && !state_.confirm_close && state_.error_message.empty())
    ImGui::OpenPopup("Replace the session?");
  if (BeginModal("Replace the session?")) {
    ImGui::Text("The session has unsaved changes. %s replaces it.", state_.pending_replace_what.c_str());
    if (state_.pending_replace_is_own_file)
      ImGui::TextUnformatted("Saving the changes there would overwrite the new session: Discard opens it;\n"
                             "Cancel keeps editing (Save As keeps the changes in another file).");
    auto go_on = [&](bool save) {
      std::function<void()> replace = std::move(state_.pending_replace);
      state_.pending_replace = nullptr;
      ImGui::CloseCurrentPopup();
      try {
        if (save) state_.Save();
        else state_.DiscardChanges();
      } catch (const std::exception& e) {
        state_.ShowError(e.what());
        return;  // not saved: the session stays
      }
      replace();
    };
    if (!state_.pending_replace_is_own_file) {
      if (ModalButton("Save and open")) go_on(true);
      ImGui::SameLine();
    }
    if (ModalButton("Discard")) go_on(false);
    ImGui::SameLine();
    if (ModalButton("Cancel") || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false)) {
      state_.pending_replace = nullptr;
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  if (!state_.recovery_offer.empty()) ImGui::OpenPopup("Recover");
  if (BeginModal("Recover")) {
    ImGui::TextUnformatted(DescribeRecovery(state_.recovery_offer).c_str());
    if (ModalButton("Restore autosave")) {
      try {
        state_.SetDocument(RecoverDocument(state_.recovery_offer));
      } catch (const std::exception& e) {
        state_.ShowError(e.what());
      }
      state_.recovery_offer.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ModalButton("Keep the saved file")) {
      std::error_code ec;
      fs::remove(AutosavePath(state_.recovery_offer), ec);
      state_.recovery_offer.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  DrawVideoQuestion();
}

// One dialog for both questions about the session's video (AppState):
// where it went, or whether the different file in its place is the same
// recording. Its ID is the same under both titles.
void StudioApp::DrawVideoQuestion() {
  const bool other_file = !state_.video_other_file.empty() && !state_.video_other_file_kept;
  // Asked when no other question is: a modal opened every frame beside
  // another (Unsaved changes, an error) closed it and was closed by it, each
  // frame, and the studio showed neither and took no input.
  const bool other_question = !state_.recovery_offer.empty() || state_.confirm_close || state_.pending_replace ||
                              !state_.error_message.empty() || !state_.export_to_confirm.format.empty() ||
                              browser_open_;
  if ((state_.video_missing || other_file) && state_.doc && !other_question)
    ImGui::OpenPopup("Video not found###video");
  if (!BeginModal(other_file ? "Not the video processed###video" : "Video not found###video")) return;
  if (!(state_.video_missing || other_file) || !state_.doc) {  // answered elsewhere: a drop, an undo, another session
    ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    return;
  }
  // Wrapped to the window, the file's name first: a long path had been cut
  // before it, and the name is what one looks for.
  const fs::path old_path = state_.doc ? fs::path(state_.doc->session.source.path) : fs::path();
  const float wrap = std::min(ImGui::GetIO().DisplaySize.x - Px(48), Px(560));
  AppState::RelocationAttempt& attempt = state_.relocation;
  if (ImGui::IsWindowAppearing() && attempt.serial == relocate_shown_serial_) {
    relocate_path_ = old_path.string();  // to edit, rather than type again
    attempt.path = relocate_path_;  // the same attempt, shown afresh
    attempt.error.clear();
    attempt.other_bytes = other_file;
  }
  if (attempt.serial != relocate_shown_serial_) {  // chosen in the Files window, dropped on the window
    relocate_path_ = attempt.path;
    relocate_shown_serial_ = attempt.serial;
  }
  ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + wrap);
  if (other_file)
    ImGui::TextWrapped("The file at the session's video path, %s, %s. The picture may not be the frames labelled, "
                       "and export refuses it. Labels are kept; point to the video processed, or say that this is "
                       "the same recording:",
                       old_path.filename().c_str(), state_.video_other_file.c_str());
  else
    ImGui::TextWrapped("The session's video %s is not in %s. Labels are kept; point to its new location:",
                       old_path.filename().c_str(), old_path.parent_path().c_str());
  ImGui::PopTextWrapPos();
  ImGui::SetNextItemWidth(wrap);
  const bool entered = ImGui::InputText("##newpath", &relocate_path_, ImGuiInputTextFlags_EnterReturnsTrue);
  if (!attempt.error.empty()) {
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + wrap);
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", attempt.error.c_str());
    ImGui::PopTextWrapPos();
  }
  if (attempt.checking) {  // the picture is being compared on the job thread; PollJobs ends it
    const JobSnapshot job = state_.job.Snapshot();
    ImGui::Text("Comparing the picture of %s with the frames processed: %lld of %lld",
                fs::path(attempt.path).filename().c_str(), static_cast<long long>(job.done),
                static_cast<long long>(job.total));
    if (ModalButton("Stop the check")) state_.job.Cancel();
    ImGui::EndPopup();
    return;
  }
  const auto relocate = [&](bool same_recording) {
    const bool done = state_.TryRelocateVideo(relocate_path_, same_recording);
    relocate_shown_serial_ = state_.relocation.serial;  // its path is the one typed
    if (done) ImGui::CloseCurrentPopup();
  };
  if (ModalButton("Use this file") || entered) relocate(false);
  if (attempt.other_bytes && relocate_path_ == attempt.path) {
    ImGui::SameLine();
    if (ModalButton("It is the same recording")) relocate(true);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Remuxed or re-encoded, frame for frame. Its size, rotation and length are checked, and "
                        "its picture on a few frames where the session kept thumbnails of them: the session then "
                        "takes this file's fingerprint");
  }
  ImGui::SameLine();
  if (ModalButton("Browse...")) {  // the dialog comes back if the Files window is closed without a choice
    OpenBrowser("relocate");
    ImGui::CloseCurrentPopup();
  }
  ImGui::SameLine();
  if (ModalButton(other_file ? "Keep this file" : "Work without video")) {
    state_.video_missing = false;
    state_.video_other_file_kept = true;  // still not the video processed: export refuses it, File > Locate video asks
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
}

void StudioApp::DrawHelp() {
  const ImVec2 d = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(d.x / 2, d.y / 2), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.92f);
  // Sized to its table where that fits; in a narrow window (640x480) the
  // window's size, the descriptions wrapped (they had run off its edge).
  const bool narrow = d.x < Px(900);
  if (narrow) ImGui::SetNextWindowSize(ImVec2(d.x - 16, d.y - 16), ImGuiCond_Always);
  if (ImGui::Begin("Keyboard shortcuts", &state_.view.show_help,
                   (narrow ? 0 : ImGuiWindowFlags_AlwaysAutoResize) | ImGuiWindowFlags_NoCollapse)) {
    if (ImGui::BeginTable("keys", 2,
                          ImGuiTableFlags_RowBg | (narrow ? ImGuiTableFlags_SizingStretchProp : ImGuiTableFlags_SizingFixedFit))) {
      // Wrapped only in the narrow layout: the wide one sizes itself to the
      // text, which wrapped text would shrink to one character.
      auto cell = [narrow](const char* text) {
        if (narrow) ImGui::TextWrapped("%s", text);
        else ImGui::TextUnformatted(text);
      };
      for (const HelpRow& row : kHelp) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        cell(row.keys);
        ImGui::TableNextColumn();
        cell(row.action);
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

namespace {

// `path` itself or its nearest ancestor that is a folder; empty when none is.
fs::path NearestExistingFolder(fs::path path) {
  std::error_code ec;
  while (!path.empty() && !fs::is_directory(path, ec)) {
    if (path == path.parent_path()) return {};
    path = path.parent_path();
  }
  return path;
}

}  // namespace

// The Files window opens where a user would look first: for the session's
// video, the nearest folder of its old place that is still there, with its
// file name to find; for Save as, the session's folder and name; otherwise
// where the window was last.
void StudioApp::OpenBrowser(const char* purpose) {
  browser_open_ = true;
  browser_purpose_ = purpose;
  browser_clicked_.clear();
  if (!state_.doc) return;
  const fs::path file = browser_purpose_ == "relocate" ? fs::path(state_.doc->session.source.path)
                        : browser_purpose_ == "save_as" ? state_.doc->path
                                                        : fs::path();
  if (file.empty()) return;
  if (fs::path folder = NearestExistingFolder(fs::absolute(file).parent_path()); !folder.empty()) browser_dir_ = folder;
  browser_name_ = file.filename().string();
}

void StudioApp::DrawFileBrowser() {
  state_.geometry.browser_entries.clear();
  if (!browser_open_) return;
  const ImVec2 d = ImGui::GetIO().DisplaySize;
  // Inside the window however small it is: its title, name field and OK had
  // been off-screen below 600x420, with no way out.
  ImGui::SetNextWindowPos(ImVec2(d.x / 2, d.y / 2), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(std::min(Px(600), d.x - 16), std::min(Px(420), d.y - 16)), ImGuiCond_Appearing);
  if (!ImGui::Begin("Files", &browser_open_, ImGuiWindowFlags_NoCollapse)) {
    ImGui::End();
    return;
  }
  if (ImGui::IsWindowFocused(ImGuiFocusedFlags_ChildWindows) && ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false))
    browser_open_ = false;
  bool confirmed = false;  // a double click on a file, Enter in the name, or OK
  ImGui::Text("%s: %s", browser_purpose_.c_str(), browser_dir_.c_str());
  if (ImGui::Button("..")) browser_dir_ = browser_dir_.parent_path();
  ImGui::BeginChild("entries", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() * 1.5f), true);
  std::vector<fs::directory_entry> entries;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(browser_dir_, fs::directory_options::skip_permission_denied, ec))
    if (e.path().filename().string()[0] != '.') entries.push_back(e);
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    if (a.is_directory() != b.is_directory()) return a.is_directory();
    return a.path().filename() < b.path().filename();
  });
  for (const auto& e : entries) {
    const std::string name = e.path().filename().string() + (e.is_directory() ? "/" : "");
    const bool clicked = ImGui::Selectable(name.c_str(), browser_name_ == name, ImGuiSelectableFlags_AllowDoubleClick);
    if (ImGui::IsItemVisible()) state_.geometry.browser_entries[name] = LastItemCentre();
    if (clicked) {
      // A double click opens the file both clicks were on: after one that
      // entered a folder, the second lands on whatever is in that row now
      // (Save as had overwritten it).
      const bool second_on_same = ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left) &&
                                  browser_clicked_ == browser_dir_ / name;
      browser_clicked_ = browser_dir_ / name;
      if (e.is_directory()) {
        browser_dir_ = e.path();
      } else {
        browser_name_ = name;
        confirmed = second_on_same;
      }
    }
  }
  ImGui::EndChild();
  const float buttons_w = ButtonWidth("OK") + ButtonWidth("Cancel") + 2 * ImGui::GetStyle().ItemSpacing.x;
  ImGui::SetNextItemWidth(std::max(Px(80), ImGui::GetContentRegionAvail().x - buttons_w));
  confirmed |= ImGui::InputText("##name", &browser_name_, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  confirmed |= ImGui::Button("OK");
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) browser_open_ = false;
  if (confirmed && !browser_name_.empty()) {
    const fs::path chosen = browser_dir_ / browser_name_;
    try {
      if (browser_purpose_ == "open") state_.OpenSessionAsking(chosen);
      else if (browser_purpose_ == "save_as") state_.SaveAs(chosen);
      else if (browser_purpose_ == "relocate") state_.TryRelocateVideo(chosen.string(), false);  // else the dialog says why
      else if (browser_purpose_ == "process") {
        fs::path out = chosen;
        out.replace_extension(".session.json");
        state_.StartProcessing(chosen, out);
      }
      browser_open_ = false;
    } catch (const std::exception& e) {
      state_.ShowError(e.what());
    }
  }
  ImGui::End();
}

}  // namespace egonav::ui
