// Bottom panel: transport controls, the v / w signal plots with their
// thresholds, and the action strip; all on the shared time axis.
#include <cstdio>

#include <imgui.h>

#include "ui/app/app_state.h"
#include "ui/panels/panel.h"
#include "ui/plot/time_plot.h"
#include "ui/timeline/timeline.h"

namespace egonav::ui {
namespace {

class TimelinePanel : public Panel {
 public:
  const char* Title() const override { return "Timeline"; }
  PanelSlot Slot() const override { return PanelSlot::kBottom; }

  void Draw(AppState& app) override {
    if (!app.doc) {
      ImGui::TextDisabled("No session.");
      return;
    }
    DrawTransport(app);
    DrawSignals(app);
    timeline_.Draw(app);
  }

  static void DrawTransport(AppState& app) {
    ViewState& v = app.view;
    const int64_t first = app.first_frame(), last = first + app.frame_count() - 1;
    if (ImGui::Button("|<")) app.SetFrame(first);
    ImGui::SameLine();
    if (ImGui::Button("<")) app.Step(-1);
    ImGui::SameLine();
    if (ImGui::Button(v.playing ? "Pause" : "Play", ImVec2(50, 0))) v.playing = !v.playing;
    ImGui::SameLine();
    if (ImGui::Button(">")) app.Step(1);
    ImGui::SameLine();
    if (ImGui::Button(">|")) app.SetFrame(last);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90);
    long long frame = v.frame;
    if (ImGui::InputScalar("frame", ImGuiDataType_S64, &frame, nullptr, nullptr, "%lld",
                           ImGuiInputTextFlags_EnterReturnsTrue))
      app.SetFrame(frame);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80);
    double t = (v.frame - first) / app.fps();
    if (ImGui::InputDouble("s", &t, 0, 0, "%.2f", ImGuiInputTextFlags_EnterReturnsTrue))
      app.SetFrame(first + static_cast<int64_t>(t * app.fps() + 0.5));
    ImGui::SameLine();
    static const double kSpeeds[] = {0.25, 0.5, 1, 2, 4};
    char label[16];
    std::snprintf(label, sizeof(label), "%gx", v.speed);
    ImGui::SetNextItemWidth(60);
    if (ImGui::BeginCombo("speed", label)) {
      for (double s : kSpeeds) {
        std::snprintf(label, sizeof(label), "%gx", s);
        if (ImGui::Selectable(label, s == v.speed)) v.speed = s;
      }
      ImGui::EndCombo();
    }
    ImGui::SameLine();
    int tool = static_cast<int>(v.tool);
    ImGui::RadioButton("scrub", &tool, 0);
    ImGui::SameLine();
    ImGui::RadioButton("paint (B)", &tool, 1);
    ImGui::SameLine();
    ImGui::RadioButton("select", &tool, 2);
    v.tool = static_cast<Tool>(tool);
    if (v.selection) {
      ImGui::SameLine();
      ImGui::Text("sel %lld-%lld", static_cast<long long>(v.selection->begin), static_cast<long long>(v.selection->end));
    }
  }

  void DrawSignals(AppState& app) {
    ViewState& v = app.view;
    ImGui::Checkbox("raw", &v.show_raw);
    ImGui::SameLine();
    ImGui::Checkbox("clipped", &v.show_clipped);
    ImGui::SameLine();
    ImGui::Checkbox("median", &v.show_median);
    ImGui::SameLine();
    ImGui::Checkbox("filtered", &v.show_filtered);
    const auto& d = app.derived;
    const auto& mo = app.doc->session.motion;
    int64_t cursor = app.Position(v.frame);
    // The strip (ruler, five lanes, legend) needs ~175 px; the plots share the rest.
    const float plot_h = std::max(36.0f, (ImGui::GetContentRegionAvail().y - 175) / 2);
    auto series_for = [&](const std::vector<float>& raw, const std::vector<float>& clipped,
                          const std::vector<float>& median, const std::vector<float>& filtered,
                          std::vector<PlotSeries>& out) {
      if (v.show_raw) out.push_back({"raw", raw.data(), raw.size(), IM_COL32(120, 120, 130, 255)});
      if (v.show_clipped) out.push_back({"clipped", clipped.data(), clipped.size(), IM_COL32(200, 140, 80, 255)});
      if (v.show_median) out.push_back({"median", median.data(), median.size(), IM_COL32(160, 110, 220, 255)});
      if (v.show_filtered)
        out.push_back({"filtered", filtered.data(), filtered.size(), IM_COL32(80, 180, 255, 255), 1.5f});
    };
    std::vector<PlotSeries> vs, ws;
    series_for(d.v_raw, d.v_clipped, d.v_median, d.v_filtered, vs);
    series_for(d.w_raw, d.w_clipped, d.w_median, d.w_filtered, ws);
    const PlotLine v_lines[] = {{"forward", mo.forward_threshold, IM_COL32(90, 220, 90, 255)},
                                {"backward", mo.backward_threshold, IM_COL32(230, 80, 80, 255)}};
    const double w_thr = mo.TurnThresholdRadPerSecond(app.fps());
    const PlotLine w_lines[] = {{"turn", w_thr, IM_COL32(240, 180, 40, 255)}, {"", -w_thr, IM_COL32(240, 180, 40, 255)}};
    const double v_span = std::max(std::abs(mo.v_clip_min), std::abs(mo.v_clip_max)) * 1.2;
    const double w_span = std::max(std::abs(mo.w_clip_min_rad_s), std::abs(mo.w_clip_max_rad_s)) * 1.2;
    PlotResult r1 = TimePlot("v", v.axis, cursor, vs, v_lines, {.y_min = -v_span, .y_max = v_span, .height_px = plot_h, .y_unit = " v"});
    PlotResult r2 = TimePlot("w", v.axis, cursor, ws, w_lines, {.y_min = -w_span, .y_max = w_span, .height_px = plot_h, .y_unit = " rad/s"});
    if (r1.cursor_moved || r2.cursor_moved) app.SetFrame(app.first_frame() + cursor);
  }

 private:
  Timeline timeline_;
};

}  // namespace

std::unique_ptr<Panel> MakeTimelinePanel() { return std::make_unique<TimelinePanel>(); }

}  // namespace egonav::ui
