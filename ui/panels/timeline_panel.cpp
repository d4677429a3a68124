// Bottom panel: transport controls, the thumbnail strip, the v / w signal
// plots with their thresholds, and the action strip; all on the shared time axis.
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <span>
#include <unordered_map>

#include <imgui.h>

#include "ui/app/app_state.h"
#include "ui/commands/session_commands.h"
#include "ui/gfx/texture.h"
#include "ui/gfx/theme.h"
#include "ui/panels/layout.h"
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
    const float start_y = ImGui::GetCursorPosY();
    DrawTransport(app);
    // Short of room, the thumbnails give way first: the strip with its legend
    // and two readable plots always show.
    const float spacing = ImGui::GetStyle().ItemSpacing.y;
    const float without_thumbs =
        ImGui::GetFrameHeightWithSpacing() + 2 * (Px(kMinPlotHeight) + spacing) + StripHeight();
    thumbs_had_room_ = ImGui::GetContentRegionAvail().y >= without_thumbs + Px(kThumbStripHeight) + spacing;
    const bool thumbs = app.view.show_thumbnails && thumbs_had_room_;
    if (thumbs)
      DrawThumbnails(app);
    else
      app.geometry.thumbs_y0 = app.geometry.thumbs_y1 = 0;
    // Shorter still, the plots give way to the action strip, which is what a
    // labeller paints on (at 1280x720 and 150 % the strip had been below the
    // panel, behind its scroll bar).
    // Measured as last drawn, at this UI size and width (the legend wraps):
    // anything else is measured again by drawing them.
    const float signals_y = ImGui::GetCursorPosY(), width = ImGui::GetContentRegionAvail().x;
    if (measured_scale_ != Px(1) || measured_width_ != width) signals_min_h_ = strip_h_ = 0;
    measured_scale_ = Px(1);
    measured_width_ = width;
    // The plots shrink below their usual least height before they go.
    const float signals_tiny_h = signals_min_h_ - 2 * (Px(kMinPlotHeight) - Px(kTinyPlotHeight));
    const bool plots_fit = signals_min_h_ <= 0 || strip_h_ <= 0 ||
                           ImGui::GetContentRegionAvail().y + Px(2) >= signals_tiny_h + strip_h_;
    if (plots_fit) {
      DrawSignals(app);
      signals_min_h_ = ImGui::GetCursorPosY() - signals_y - 2 * (plot_h_ - Px(kMinPlotHeight));
    } else {
      ImGui::AlignTextToFramePadding();
      ImGui::TextDisabled("signal plots: no room here (drag the Timeline's title bar up, or a taller window)");
    }
    app.geometry.signal_plots_shown = plots_fit;
    const float signals_h = ImGui::GetCursorPosY() - signals_y;
    app.geometry.strip_y0 = ImGui::GetCursorScreenPos().y;
    const float strip_y = ImGui::GetCursorPosY();
    timeline_.Draw(app);
    strip_h_ = ImGui::GetCursorPosY() - strip_y;
    // What it takes without thumbnails and with the smallest plots, for the
    // layout of a window too short for the usual share (StudioApp::Frame).
    app.geometry.timeline_min_content_h = ImGui::GetCursorPosY() - start_y - signals_h + signals_min_h_ -
                                          (thumbs ? Px(kThumbStripHeight) + spacing : 0.0f);
  }

  // The smallest "nice" frame step (1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 x 10^k)
  // of at least `min_frames`: slots stay within 25 % of a thumbnail's width and
  // the grid only changes at these values, so zooming reuses cached thumbnails.
  static int64_t ThumbnailStep(double min_frames) {
    static const double kMantissa[] = {1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8};
    for (double decade = 1;; decade *= 10)
      for (double m : kMantissa)
        if (std::llround(m * decade) >= min_frames) return std::max<int64_t>(1, std::llround(m * decade));
  }

  // Thumbnails along the shared time axis, one per slot of ThumbnailStep
  // frames, decoded by the ThumbnailCache worker. Click or drag to seek.
  void DrawThumbnails(AppState& app) {
    const float label_w = AxisLabelWidth(), strip_h = Px(kThumbStripHeight);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float width = std::max(ImGui::GetContentRegionAvail().x, label_w + Px(20));
    ImGui::InvisibleButton("##thumbs", ImVec2(width, strip_h));
    const float x0 = origin.x + label_w, w = width - label_w;
    app.geometry.thumbs_x0 = x0;
    app.geometry.thumbs_y0 = origin.y;
    app.geometry.thumbs_y1 = origin.y + strip_h;
    TimeAxis& axis = app.view.axis;
    ImGuiIO& io = ImGui::GetIO();
    if (ImGui::IsItemHovered() && io.MouseWheel != 0)
      axis.Zoom(axis.FromPixel(io.MousePos.x, x0, w), std::pow(0.8, io.MouseWheel));
    if (ImGui::IsItemActive() && ImGui::IsMouseDown(ImGuiMouseButton_Left) && io.MousePos.x >= x0)
      app.SetFrame(app.first_frame() + static_cast<int64_t>(std::floor(axis.FromPixel(io.MousePos.x, x0, w))));
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddText(ImVec2(origin.x + 2, origin.y + (strip_h - ImGui::GetFontSize()) / 2), IM_COL32(190, 190, 200, 255), "video");
    dl->AddRectFilled(ImVec2(x0, origin.y), ImVec2(x0 + w, origin.y + strip_h), IM_COL32(16, 17, 20, 255));
    if (!app.thumbnails || app.frame_count() == 0) return;
    const auto& src = app.doc->session.source;
    const float thumb_h = strip_h - 4;
    const float aspect = src.width > 0 && src.height > 0 ? static_cast<float>(src.width) / src.height : 16.0f / 9;
    const float thumb_w = thumb_h * aspect;
    const double px_per_frame = w / axis.span();
    const int64_t step = ThumbnailStep(thumb_w / px_per_frame);
    const int64_t first = app.first_frame(), n = app.frame_count();
    std::vector<int64_t> wanted;
    for (int64_t pos = static_cast<int64_t>(std::floor(axis.begin / step)) * step; pos < axis.end && pos < n; pos += step)
      if (pos >= 0) wanted.push_back(first + pos);
    app.thumbnails->Request(wanted);
    if (app.wait_for_frames) app.thumbnails->WaitForRequested(60.0);
    else if (!app.thumbnails->WaitForRequested(0) && app.thumbnails->LastError().empty()) app.awaiting_background = true;
    dl->PushClipRect(ImVec2(x0, origin.y), ImVec2(x0 + w, origin.y + strip_h), true);
    for (int64_t frame : wanted) {
      const float xa = std::floor(axis.ToPixel(static_cast<double>(frame - first), x0, w));
      const float xb = std::floor(axis.ToPixel(static_cast<double>(frame - first + step), x0, w));
      const float slot_w = std::min(thumb_w, xb - xa - 1);
      const ImVec2 a(xa, origin.y + 2), b(xa + slot_w, origin.y + 2 + thumb_h);
      Texture* tex = ThumbTexture(app, frame);
      if (tex) {
        dl->AddImage(tex->imgui_id(), a, b, ImVec2(0, 0), ImVec2(slot_w / thumb_w, 1));
      } else {
        dl->AddRectFilled(a, b, IM_COL32(34, 36, 42, 255));
      }
    }
    const float xc = std::floor(axis.ToPixel(app.Position(app.view.frame) + 0.5, x0, w));
    dl->AddLine(ImVec2(xc, origin.y), ImVec2(xc, origin.y + strip_h), IM_COL32(255, 255, 255, 230), 1.0f);
    dl->PopClipRect();
  }

  // The GL texture of a decoded thumbnail, uploaded once (kept for the ~512 most recent).
  Texture* ThumbTexture(AppState& app, int64_t frame) {
    if (app.thumbnails.get() != thumbs_owner_) {
      thumb_textures_.clear();
      thumb_lru_.clear();
      thumbs_owner_ = app.thumbnails.get();
    }
    auto it = thumb_textures_.find(frame);
    if (it != thumb_textures_.end()) return it->second.get();
    auto image = app.thumbnails->Get(frame);
    if (!image) return nullptr;
    auto tex = std::make_unique<Texture>();
    tex->Upload(*image);
    Texture* out = tex.get();
    thumb_textures_[frame] = std::move(tex);
    thumb_lru_.push_back(frame);
    if (thumb_lru_.size() > 512) {
      thumb_textures_.erase(thumb_lru_.front());
      thumb_lru_.pop_front();
    }
    return out;
  }

  void DrawTransport(AppState& app) {
    ViewState& v = app.view;
    const int64_t first = app.first_frame(), last = first + app.frame_count() - 1;
    if (ImGui::Button("|<")) app.SetFrame(first);
    ImGui::SameLine();
    if (ImGui::Button("<")) app.Step(-1);
    ImGui::SameLine();
    if (ImGui::Button(v.playing ? "Pause" : "Play", ImVec2(ButtonWidth("Pause"), 0))) v.playing = !v.playing;
    ImGui::SameLine();
    if (ImGui::Button(">")) app.Step(1);
    ImGui::SameLine();
    if (ImGui::Button(">|")) app.SetFrame(last);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(Px(90));
    long long frame = v.frame;
    if (ImGui::InputScalar("frame", ImGuiDataType_S64, &frame, nullptr, nullptr, "%lld",
                           ImGuiInputTextFlags_EnterReturnsTrue))
      app.SetFrame(frame);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(Px(80));
    double t = (v.frame - first) / app.fps();
    if (ImGui::InputDouble("s", &t, 0, 0, "%.2f", ImGuiInputTextFlags_EnterReturnsTrue))
      app.SetFrame(first + static_cast<int64_t>(t * app.fps() + 0.5));
    ImGui::SameLine();
    char label[16];
    std::snprintf(label, sizeof(label), "%gx", v.speed);
    ImGui::SetNextItemWidth(Px(60));
    if (ImGui::BeginCombo("speed", label)) {
      for (double s : kPlaybackSpeeds) {
        std::snprintf(label, sizeof(label), "%gx", s);
        if (ImGui::Selectable(label, s == v.speed)) v.speed = s;
      }
      ImGui::EndCombo();
    }
    // The tools and what follows wrap onto a second row in a narrow window.
    int tool = static_cast<int>(v.tool);
    SameLineIfFitsWidth(CheckboxWidth("scrub"));
    ImGui::RadioButton("scrub", &tool, 0);
    SameLineIfFitsWidth(CheckboxWidth("paint (B)"));
    ImGui::RadioButton("paint (B)", &tool, 1);
    SameLineIfFitsWidth(CheckboxWidth("select"));
    ImGui::RadioButton("select", &tool, 2);
    v.tool = static_cast<Tool>(tool);
    // Ticked but without room (the strip gives way first), it says so.
    const char* thumbs_label = v.show_thumbnails && !thumbs_had_room_ ? "thumbnails (no room)" : "thumbnails";
    SameLineIfFitsWidth(CheckboxWidth(thumbs_label), Px(18));
    ImGui::Checkbox(thumbs_label, &v.show_thumbnails);
    if (thumbs_label[10] != 0 && ImGui::IsItemHovered())
      ImGui::SetTooltip("drag the Timeline's title bar up, or enlarge the window, to show them");
    if (v.selection) {
      char text[96];
      std::snprintf(text, sizeof(text), "sel %s (%lld frames)", FramesText(*v.selection).c_str(),
                    static_cast<long long>(v.selection->size()));
      SameLineIfFitsWidth(ImGui::CalcTextSize(text).x);
      ImGui::TextUnformatted(text);
    }
  }

  void DrawSignals(AppState& app) {
    ViewState& v = app.view;
    const auto& d = app.derived;
    const auto& mo = app.doc->session.motion;
    // The row above the plots is their legend: each stage's checkbox with its
    // colour, then the thresholds' (a legend inside the plots had hidden the
    // first half second of the data).
    constexpr uint32_t kRaw = IM_COL32(120, 120, 130, 255), kClipped = IM_COL32(200, 140, 80, 255),
                       kMedian = IM_COL32(160, 110, 220, 255), kFiltered = IM_COL32(80, 180, 255, 255);
    constexpr uint32_t kForward = IM_COL32(90, 220, 90, 255), kBackward = IM_COL32(230, 80, 80, 255),
                       kTurn = IM_COL32(240, 180, 40, 255), kTurnInPlace = IM_COL32(60, 200, 180, 255);
    ImGui::AlignTextToFramePadding();
    ImGui::TextDisabled("signals");
    CheckboxWithSwatch("raw", &v.show_raw, kRaw);
    CheckboxWithSwatch("clipped", &v.show_clipped, kClipped);
    CheckboxWithSwatch("median", &v.show_median, kMedian);
    CheckboxWithSwatch("filtered", &v.show_filtered, kFiltered);
    // Where the camera stands still (yaw source 'path'), a turn on the spot has its own threshold.
    const double w_thr = mo.TurnThresholdRadPerSecond(app.fps());
    const double w_in_place = mo.in_place_turn_threshold_rad_s;
    const bool in_place_shown =
        mo.yaw_source == motion::YawSource::kPath && w_in_place > 0 && std::abs(w_in_place - w_thr) > 1e-9;
    SameLineIfFitsWidth(ImGui::CalcTextSize("thresholds").x, Px(18));
    ImGui::AlignTextToFramePadding();
    ImGui::TextDisabled("thresholds");
    // With their values: the plots' margin has room for them only when the
    // plots are tall (at their smallest, none had shown anywhere).
    // A threshold past its clip limit can never fire, and is off the plot
    // (which spans 1.2 x the limit): the legend says so.
    app.geometry.threshold_legend.clear();
    auto entry = [&](const char* name, double value, bool both_signs, uint32_t colour, bool past_clip) {
      char text[96];
      std::snprintf(text, sizeof text, both_signs ? "%s \xC2\xB1%.2f%s" : "%s %.2f%s", name, value,  // U+00B1
                    past_clip ? " (past the clip limit: never)" : "");
      LegendEntry(text, colour);
      app.geometry.threshold_legend.push_back(text);
    };
    entry("forward", mo.forward_threshold, false, kForward, mo.forward_threshold >= mo.v_clip_max);
    entry("backward", mo.backward_threshold, false, kBackward, mo.backward_threshold <= mo.v_clip_min);
    entry("turn", w_thr, true, kTurn, w_thr >= mo.w_clip_max_rad_s && -w_thr <= mo.w_clip_min_rad_s);
    if (in_place_shown)
      entry("turn in place", w_in_place, true, kTurnInPlace,
            w_in_place >= mo.w_clip_max_rad_s && -w_in_place <= mo.w_clip_min_rad_s);
    int64_t cursor = app.Position(v.frame);
    // The strip (ruler, five lanes, legend) needs ~175 px; the plots share the rest.
    const float plot_h =
        std::max(Px(kTinyPlotHeight),
                 (ImGui::GetContentRegionAvail().y - StripHeight()) / 2 - ImGui::GetStyle().ItemSpacing.y);
    plot_h_ = plot_h;
    auto series_for = [&](const std::vector<float>& raw, const std::vector<float>& clipped,
                          const std::vector<float>& median, const std::vector<float>& filtered,
                          std::vector<PlotSeries>& out) {
      if (v.show_raw) out.push_back({"raw", raw.data(), raw.size(), kRaw});
      if (v.show_clipped) out.push_back({"clipped", clipped.data(), clipped.size(), kClipped});
      if (v.show_median) out.push_back({"median", median.data(), median.size(), kMedian});
      if (v.show_filtered) out.push_back({"filtered", filtered.data(), filtered.size(), kFiltered, 1.5f});
    };
    std::vector<PlotSeries> vs, ws;
    series_for(d.v_raw, d.v_clipped, d.v_median, d.v_filtered, vs);
    series_for(d.w_raw, d.w_clipped, d.w_median, d.w_filtered, ws);
    const PlotLine v_lines[] = {{"forward", mo.forward_threshold, kForward},
                                {"backward", mo.backward_threshold, kBackward}};
    std::vector<PlotLine> w_lines = {{"turn", w_thr, kTurn}, {"", -w_thr, kTurn}};
    if (in_place_shown) {
      // Teal, apart from the walking threshold's amber and from every series' colour.
      w_lines.push_back({"turn in place", w_in_place, kTurnInPlace});
      w_lines.push_back({"", -w_in_place, kTurnInPlace});
    }
    const double v_span = PlotSpan(d.v_reach, v_lines,
                                   std::max(std::abs(mo.v_clip_min), std::abs(mo.v_clip_max)));
    const double w_span = PlotSpan(d.w_reach, w_lines,
                                   std::max(std::abs(mo.w_clip_min_rad_s), std::abs(mo.w_clip_max_rad_s)));
    // v's unit is the preset's: a cosine has none ("1.2 v" had read as volts).
    const std::string v_unit = mo.forward_signal == motion::ForwardSignal::kCosine ? " cos" : " units/s";
    const PlotOptions v_options{.y_min = -v_span, .y_max = v_span, .height_px = plot_h, .y_unit = v_unit,
                                .legend = false,
                                .frame_offset = app.first_frame(),
                                .time_of_frame_s = [&frames = app.doc->session.frames](int64_t k) {
                                  if (frames.empty()) return 0.0;
                                  return frames[std::min(static_cast<size_t>(std::max<int64_t>(k, 0)),
                                                         frames.size() - 1)].t_s;
                                }};
    PlotOptions w_options = v_options;
    w_options.y_min = -w_span;
    w_options.y_max = w_span;
    w_options.y_unit = " rad/s";
    PlotResult r1 = TimePlot("v", v.axis, cursor, vs, v_lines, v_options);
    PlotResult r2 = TimePlot("w", v.axis, cursor, ws, w_lines, w_options);
    if (r1.cursor_moved || r2.cursor_moved) app.SetFrame(app.first_frame() + cursor);
  }

 private:
  // The half-height of a plot: what the signal reaches (DerivedData, over
  // the whole session so that panning does not rescale) and the thresholds,
  // with room above; at most the clip limit's. Scaled to the clip limits
  // alone, a w within +-0.5 had filled a third of a +-1.8 plot and its +-0.3
  // band a few pixels. Rare spikes of the raw and clipped signals run off it.
  static double PlotSpan(double signal_reach, std::span<const PlotLine> lines, double clip_limit) {
    double reach = signal_reach;
    for (const PlotLine& line : lines) reach = std::max(reach, std::abs(line.y));
    const double cap = clip_limit > 0 ? clip_limit * 1.2 : std::numeric_limits<double>::infinity();
    const double span = std::min(cap, reach * 1.25);
    return span > 0 ? span : 1.0;
  }

  // At 1x (theme.h). The layout asks for plots of kMinPlotHeight; short of
  // that they shrink to kTinyPlotHeight, then give way to the strip.
  static constexpr float kThumbStripHeight = 50.0f, kMinPlotHeight = 44.0f, kTinyPlotHeight = 24.0f;
  float StripHeight() const { return timeline_.Height() + 4; }

  Timeline timeline_;
  float plot_h_ = 0;  // each plot's height in the last frame
  float signals_min_h_ = 0;  // the legend and both plots at their smallest, as last drawn (0: not yet)
  float strip_h_ = 0;        // the action strip with its legend, as last drawn
  float measured_scale_ = 0, measured_width_ = 0;  // Px(1) and the width they were measured at
  const void* thumbs_owner_ = nullptr;
  bool thumbs_had_room_ = true;  // last frame: the thumbnail strip fitted
  std::unordered_map<int64_t, std::unique_ptr<Texture>> thumb_textures_;
  std::deque<int64_t> thumb_lru_;
};

}  // namespace

std::unique_ptr<Panel> MakeTimelinePanel() { return std::make_unique<TimelinePanel>(); }

}  // namespace egonav::ui
