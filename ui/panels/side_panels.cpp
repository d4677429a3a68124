// The side tabs: trajectory, parameters, episodes (prompts, tags, trim,
// split), review (statistics + queue) and history (undo list).
#include <cmath>
#include <cstdio>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "core/geometry/rotation.h"
#include "core/motion/motion_options.h"
#include "core/util/json_io.h"
#include "ui/app/app_state.h"
#include "ui/commands/session_commands.h"
#include "ui/gfx/palette.h"
#include "ui/panels/panel.h"

namespace egonav::ui {
namespace {

class TrajectoryPanel : public Panel {
 public:
  const char* Title() const override { return "Trajectory"; }
  PanelSlot Slot() const override { return PanelSlot::kSide; }
  void Draw(AppState& app) override {
    if (!app.doc || app.doc->session.frames.empty()) return;
    const auto& s = app.doc->session;
    // Bird's-eye view in the robot frame of the first camera: x forward, y left.
    const Eigen::Matrix3d robot_from_cam = geometry::RobotFromCamera(s.mounting.pitch_down_rad, s.mounting.roll_rad);
    std::vector<Eigen::Vector2d> vo(s.frames.size()), uni(s.frames.size());
    double x = 0, y = 0, th = 0;
    for (size_t k = 0; k < s.frames.size(); ++k) {
      const Eigen::Vector3d p = robot_from_cam * s.frames[k].world_from_cam.translation();
      vo[k] = {p.x(), p.y()};
      // Integrated unicycle of the final discrete actions (robot commands).
      if (k > 0) {
        const double dt = s.frames[k].t_s - s.frames[k - 1].t_s;
        const auto cmd = motion::ToBaseCommand(app.derived.labels[k - 1], s.motion.forward_speed_m_s, s.motion.turn_rate_rad_s);
        x += cmd.linear_m_s * std::cos(th) * dt;
        y += cmd.linear_m_s * std::sin(th) * dt;
        th += cmd.angular_rad_s * dt;
      }
      uni[k] = {x, y};
    }
    ImGui::TextColored(ImVec4(0.3f, 0.8f, 1, 1), "VO (no scale)");
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(1, 0.6f, 0.2f, 1), "unicycle of final actions (m)");
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 size = ImGui::GetContentRegionAvail();
    if (size.x < 20 || size.y < 20) return;
    ImGui::Dummy(size);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p0, ImVec2(p0.x + size.x, p0.y + size.y), IM_COL32(20, 22, 26, 255));
    auto draw = [&](const std::vector<Eigen::Vector2d>& pts, uint32_t colour) {
      Eigen::Vector2d lo = pts[0], hi = pts[0];
      for (const auto& p : pts) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      const double span = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-6});
      const double scale = 0.9 * std::min(size.x, size.y) / span;
      const Eigen::Vector2d mid = (lo + hi) / 2;
      // Screen: forward (x) up, left (y) to the left.
      auto to_screen = [&](const Eigen::Vector2d& p) {
        return ImVec2(p0.x + size.x / 2 - float((p.y() - mid.y()) * scale), p0.y + size.y / 2 - float((p.x() - mid.x()) * scale));
      };
      std::vector<ImVec2> line;
      const size_t stride = std::max<size_t>(1, pts.size() / 4000);
      for (size_t k = 0; k < pts.size(); k += stride) line.push_back(to_screen(pts[k]));
      dl->AddPolyline(line.data(), static_cast<int>(line.size()), colour, 0, 1.5f);
      dl->AddCircleFilled(to_screen(pts[app.Position(app.view.frame)]), 5, colour);
    };
    draw(vo, IM_COL32(80, 200, 255, 255));
    draw(uni, IM_COL32(255, 150, 50, 255));
  }
};

class ParametersPanel : public Panel {
 public:
  const char* Title() const override { return "Parameters"; }
  PanelSlot Slot() const override { return PanelSlot::kSide; }
  void Draw(AppState& app) override {
    if (!app.doc) return;
    motion::MotionOptions o = app.doc->session.motion;
    bool changed = false;
    std::string what;
    auto track = [&](bool edited, const char* name) {
      // One slider drag = one undo entry: the group spans activation..deactivation.
      if (ImGui::IsItemActivated()) app.doc->undo.BeginGroup(std::string("change ") + name);
      if (edited) {
        changed = true;
        what = name;
      }
      if (ImGui::IsItemDeactivated() && app.doc->undo.InGroup()) app.doc->undo.EndGroup();
    };
    ImGui::Text("preset: %s", o.name.c_str());
    track(ImGui::SliderScalar("forward thr", ImGuiDataType_Double, &o.forward_threshold, &kZero, &kOne, "%.3f"), "forward threshold");
    track(ImGui::SliderScalar("backward thr", ImGuiDataType_Double, &o.backward_threshold, &kMinusOne, &kZero, "%.3f"), "backward threshold");
    track(ImGui::SliderScalar("turn thr", ImGuiDataType_Double, &o.turn_threshold, &kZero, &kTwo, "%.3f"), "turn threshold");
    track(ImGui::SliderInt("median window", &o.median_window_frames, 1, 31), "median window");
    if (o.median_window_frames % 2 == 0) o.median_window_frames += 1;
    track(ImGui::SliderInt("min run", &o.min_run_frames, 1, 120), "min run");
    track(ImGui::SliderScalar("kalman q", ImGuiDataType_Double, &o.kalman_q, &kQMin, &kOne, "%.4f", ImGuiSliderFlags_Logarithmic), "kalman q");
    track(ImGui::SliderScalar("kalman r", ImGuiDataType_Double, &o.kalman_r, &kQMin, &kTen, "%.3f", ImGuiSliderFlags_Logarithmic), "kalman r");
    int smoother = static_cast<int>(o.smoother);
    track(ImGui::Combo("smoother", &smoother, "kalman\0rts\0none\0"), "smoother");
    o.smoother = static_cast<motion::Smoother>(smoother);
    if (changed) {
      try {
        app.Do(std::make_unique<SetMotionOptionsCommand>(o, what));
      } catch (const std::exception& e) {
        app.ShowError(e.what());
      }
    }
    ImGui::Text("labels rebuilt in %.1f ms", app.derived.refresh_ms);
    for (const auto& w : o.Warnings(app.fps())) ImGui::TextColored(ImVec4(1, 0.7f, 0.2f, 1), "%s", w.c_str());
    ImGui::Separator();
    ImGui::InputText("preset file", &preset_path_);
    if (ImGui::Button("Load preset")) {
      try {
        app.Do(std::make_unique<SetMotionOptionsCommand>(motion::LoadMotionPreset(preset_path_), "preset " + preset_path_));
      } catch (const std::exception& e) {
        app.ShowError(e.what());
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("Save preset")) {
      try {
        WriteJsonFile(preset_path_, motion::ToJson(app.doc->session.motion));
        app.Notify("preset saved to " + preset_path_);
      } catch (const std::exception& e) {
        app.ShowError(e.what());
      }
    }
  }

 private:
  static constexpr double kZero = 0, kOne = 1, kTwo = 2, kTen = 10, kMinusOne = -1, kQMin = 1e-4;
  std::string preset_path_ = "preset.json";
};

class EpisodesPanel : public Panel {
 public:
  const char* Title() const override { return "Episodes"; }
  PanelSlot Slot() const override { return PanelSlot::kSide; }
  void Draw(AppState& app) override {
    if (!app.doc) return;
    auto& s = app.doc->session;
    auto& v = app.view;
    for (size_t i = 0; i < s.episodes.size(); ++i) {
      const auto& ep = s.episodes[i];
      char label[128];
      std::snprintf(label, sizeof(label), "%s  [%lld, %lld)  %.1f s", ep.id.c_str(), static_cast<long long>(ep.range.begin),
                    static_cast<long long>(ep.range.end), ep.range.size() / app.fps());
      if (ImGui::Selectable(label, v.episode == i)) {
        v.episode = i;
        app.SetFrame(ep.range.begin);
      }
    }
    if (v.episode >= s.episodes.size()) return;
    const size_t e = v.episode;
    ImGui::Separator();
    if (edit_for_ != &s.episodes[e] || edit_rev_ != app.doc->undo.revision()) {
      instruction_ = s.episodes[e].instruction;
      edit_for_ = &s.episodes[e];
      edit_rev_ = app.doc->undo.revision();
    }
    ImGui::InputTextMultiline("instruction", &instruction_, ImVec2(-1, 50));
    if (ImGui::IsItemDeactivatedAfterEdit()) app.Do(SetInstruction(s, e, instruction_));
    ImGui::TextDisabled("tags");
    for (const auto& [k, val] : s.episodes[e].tags) ImGui::BulletText("%s = %s", k.c_str(), val.c_str());
    ImGui::SetNextItemWidth(80);
    ImGui::InputText("##tk", &tag_key_);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(100);
    ImGui::InputText("##tv", &tag_value_);
    ImGui::SameLine();
    if (ImGui::Button("set tag") && !tag_key_.empty()) {
      auto tags = s.episodes[e].tags;
      if (tag_value_.empty()) tags.erase(tag_key_);
      else tags[tag_key_] = tag_value_;
      app.Do(SetTags(s, e, tags));
    }
    ImGui::TextDisabled("prompts");
    for (const auto& p : s.episodes[e].prompts)
      ImGui::BulletText("[%lld, %lld) %s", static_cast<long long>(p.range.begin), static_cast<long long>(p.range.end), p.text.c_str());
    ImGui::InputText("##prompt", &prompt_);
    ImGui::SameLine();
    if (ImGui::Button("add prompt on selection") && v.selection) {
      auto prompts = s.episodes[e].prompts;
      prompts.push_back({*v.selection, prompt_});
      app.Do(SetPrompts(s, e, prompts));
    }
    ImGui::Separator();
    if (ImGui::Button("trim to selection") && v.selection) app.Do(TrimEpisode(s, e, *v.selection));
    ImGui::SameLine();
    if (ImGui::Button("split at cursor")) app.Do(SplitEpisode(s, e, v.frame));
    ImGui::SameLine();
    if (ImGui::Button("new from selection") && v.selection) app.Do(AddEpisode(s, *v.selection));
    ImGui::SameLine();
    if (ImGui::Button("remove")) app.Do(RemoveEpisode(s, e));
  }

 private:
  const void* edit_for_ = nullptr;
  uint64_t edit_rev_ = 0;
  std::string instruction_, tag_key_ = "fruit", tag_value_, prompt_;
};

class ReviewPanel : public Panel {
 public:
  const char* Title() const override { return "Review"; }
  PanelSlot Slot() const override { return PanelSlot::kSide; }
  void Draw(AppState& app) override {
    if (!app.doc) return;
    const auto& st = app.derived.stats;
    int64_t total = 0, top = 1;
    for (auto n : st.action_frames) {
      total += n;
      top = std::max(top, n);
    }
    ImGui::Text("final labels (%lld frames, %lld corrected)", static_cast<long long>(total),
                static_cast<long long>(st.corrected_frames));
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const float bar_w = ImGui::GetContentRegionAvail().x - 150;
    for (int i = 0; i < motion::kNumActions; ++i) {
      const ImVec2 p = ImGui::GetCursorScreenPos();
      const float w = bar_w * static_cast<float>(st.action_frames[i]) / static_cast<float>(top);
      dl->AddRectFilled(ImVec2(p.x + 140, p.y + 2), ImVec2(p.x + 140 + w, p.y + 13), ActionColor(i));
      ImGui::Text("%-16s %5.1f%%", motion::ToString(motion::Action::FromIndex(i)).c_str(),
                  total ? 100.0 * st.action_frames[i] / total : 0.0);
    }
    ImGui::Separator();
    for (int s = 0; s < 5; ++s)
      ImGui::Text("%-14s %7.1f s", vo::ToString(static_cast<vo::FrameStatus>(s)), st.status_seconds[s]);
    ImGui::Separator();
    const auto& q = app.derived.review;
    ImGui::Text("review queue: %zu items", q.size());
    ImGui::SameLine();
    if (ImGui::Button("prev (P)")) Jump(app, -1);
    ImGui::SameLine();
    if (ImGui::Button("next (N)")) Jump(app, +1);
    ImGui::BeginChild("queue");
    for (size_t i = 0; i < q.size(); ++i) {
      char label[200];
      std::snprintf(label, sizeof(label), "%6lld  %-22s %s", static_cast<long long>(q[i].range.begin), ToString(q[i].kind),
                    q[i].note.c_str());
      if (ImGui::Selectable(label, app.view.review_index == i)) {
        app.view.review_index = i;
        Go(app, q[i]);
      }
    }
    ImGui::EndChild();
  }
  static void Go(AppState& app, const ReviewItem& item) {
    app.SetFrame(item.range.begin);
    app.view.selection = item.range;
    app.view.axis.Follow(static_cast<double>(app.Position(item.range.begin)));
  }
  static void Jump(AppState& app, int dir) {
    const auto& q = app.derived.review;
    if (q.empty()) return;
    auto& i = app.view.review_index;
    i = static_cast<size_t>((static_cast<int64_t>(i) + dir + static_cast<int64_t>(q.size())) % static_cast<int64_t>(q.size()));
    Go(app, q[i]);
  }
};

class HistoryPanel : public Panel {
 public:
  const char* Title() const override { return "History"; }
  PanelSlot Slot() const override { return PanelSlot::kSide; }
  void Draw(AppState& app) override {
    if (!app.doc) return;
    auto& undo = app.doc->undo;
    if (ImGui::Selectable("(opened)", undo.applied() == 0)) undo.JumpTo(0, app.doc->session);
    const auto history = undo.History();
    for (size_t i = 0; i < history.size(); ++i) {
      const bool applied = i < undo.applied();
      ImGui::PushStyleColor(ImGuiCol_Text, applied ? ImVec4(0.9f, 0.9f, 0.9f, 1) : ImVec4(0.5f, 0.5f, 0.5f, 1));
      if (ImGui::Selectable((std::to_string(i + 1) + ". " + history[i]).c_str(), i + 1 == undo.applied()))
        undo.JumpTo(i + 1, app.doc->session);
      ImGui::PopStyleColor();
    }
    app.Refresh();
  }
};

}  // namespace

void ReviewJump(AppState& app, int dir) { ReviewPanel::Jump(app, dir); }

std::unique_ptr<Panel> MakeTrajectoryPanel() { return std::make_unique<TrajectoryPanel>(); }
std::unique_ptr<Panel> MakeParametersPanel() { return std::make_unique<ParametersPanel>(); }
std::unique_ptr<Panel> MakeEpisodesPanel() { return std::make_unique<EpisodesPanel>(); }
std::unique_ptr<Panel> MakeReviewPanel() { return std::make_unique<ReviewPanel>(); }
std::unique_ptr<Panel> MakeHistoryPanel() { return std::make_unique<HistoryPanel>(); }

}  // namespace egonav::ui
