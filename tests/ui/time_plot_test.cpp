#include <limits>
// Time plot: min/max decimation and pixels of thresholds, series and cursor.
#include <cmath>

#include <imgui.h>

#include "tests/ui/gl_fixture.h"
#include "ui/plot/time_plot.h"

namespace egonav::ui {
namespace {

TEST(Decimate, EnvelopeKeepsASingleSpikeOf36000Samples) {
  std::vector<float> y(36000, 0.f);
  y[17999] = 5.f;
  y[100] = -3.f;
  auto env = DecimateMinMax(y.data(), y.size(), 0, 36000, 1000);  // 36 frames per column
  ASSERT_EQ(env.size(), 1000u);
  EXPECT_FLOAT_EQ(env[17999 / 36].hi, 5.f);
  EXPECT_FLOAT_EQ(env[100 / 36].lo, -3.f);
  int spikes = 0;
  for (const auto& e : env) {
    EXPECT_TRUE(e.valid);
    spikes += e.hi > 0;
  }
  EXPECT_EQ(spikes, 1);
}

TEST(Decimate, PartialViewAndColumnsPastTheDataAreInvalid) {
  std::vector<float> y = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9};
  auto env = DecimateMinMax(y.data(), y.size(), 5, 15, 5);  // 2 frames per column
  EXPECT_TRUE(env[0].valid);
  EXPECT_FLOAT_EQ(env[0].lo, 5);
  EXPECT_FLOAT_EQ(env[0].hi, 6);
  EXPECT_FLOAT_EQ(env[2].first, 9);
  EXPECT_FALSE(env[3].valid);
  EXPECT_FALSE(env[4].valid);
}

// NaN samples (VO measured nothing) are gaps: a column of them alone draws
// nothing, and they do not drag a column's envelope.
TEST(Decimate, NotMeasuredSamplesAreGaps) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> y = {0, 1, nan, nan, nan, nan, 6, nan, 8, 9};
  auto env = DecimateMinMax(y.data(), y.size(), 0, 10, 5);  // 2 frames per column
  EXPECT_TRUE(env[0].valid);
  EXPECT_FLOAT_EQ(env[0].hi, 1);
  EXPECT_FALSE(env[1].valid);
  EXPECT_FALSE(env[2].valid);
  ASSERT_TRUE(env[3].valid);
  EXPECT_FLOAT_EQ(env[3].first, 6);
  EXPECT_FLOAT_EQ(env[3].last, 6);
  EXPECT_FLOAT_EQ(env[3].lo, 6);
  const PlotSeries series[] = {{"raw", y.data(), y.size(), IM_COL32(120, 120, 130, 255)}};
  EXPECT_EQ(HoverReadout(series, 3, {}).back().text, "raw       not measured");
}

TEST(TimeAxis, ZoomKeepsTheFrameUnderTheMouseAndClamps) {
  TimeAxis axis;
  axis.SetLimit(36000);
  axis.Zoom(9000, 0.5);
  EXPECT_NEAR(axis.span(), 18000, 1e-6);
  EXPECT_NEAR((9000 - axis.begin) / axis.span(), 0.25, 1e-9);
  axis.Pan(-1e6);
  EXPECT_DOUBLE_EQ(axis.begin, 0);
  axis.Zoom(0, 1e-9);
  EXPECT_DOUBLE_EQ(axis.span(), axis.min_span);
}

// One plot of one series and one threshold in an 800x260 window.
cv::Mat RenderPlot(TimeAxis& axis, int64_t& cursor, const PlotSeries& series, const PlotLine& line,
                   const PlotOptions& o, PlotResult& result) {
  return testing::RenderFrames(800, 260, [&] {
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(800, 260));
    ImGui::Begin("plot", nullptr, ImGuiWindowFlags_NoDecoration);
    result = TimePlot("v", axis, cursor, {&series, 1}, {&line, 1}, o);
    ImGui::End();
  });
}

TEST(TimePlot, ThresholdLineSeriesAndCursorAtTheirPixels) {
  std::vector<float> y(36000, -0.5f);
  TimeAxis axis;
  axis.SetLimit(36000);
  int64_t cursor = 18000;
  PlotOptions o{.y_min = -1, .y_max = 1, .height_px = 200};
  PlotResult result;
  const uint32_t thr_color = IM_COL32(255, 200, 0, 255), series_color = IM_COL32(40, 120, 255, 255);
  cv::Mat img = RenderPlot(axis, cursor, {"v", y.data(), y.size(), series_color, 1.0f}, {"forward", 0.5, thr_color}, o,
                           result);
  const int x = static_cast<int>(result.x1) - 30;  // right side, clear of the legend
  const int y_thr = static_cast<int>(std::floor(result.YToPixel(0.5, o)));
  const int y_series = static_cast<int>(std::floor(result.YToPixel(-0.5, o)));
  EXPECT_NEAR(y_thr, result.y0 + 0.25 * (result.y1 - result.y0), 1.0);
  EXPECT_TRUE(testing::Near(testing::Px(img, x, y_thr), 255, 200, 0)) << testing::Px(img, x, y_thr);
  EXPECT_FALSE(testing::Near(testing::Px(img, x, y_thr + 4), 255, 200, 0));
  bool series_found = false;
  for (int dy = -1; dy <= 1; ++dy) series_found |= testing::Near(testing::Px(img, x, y_series + dy), 40, 120, 255, 40);
  EXPECT_TRUE(series_found);
  // The cursor (frame 18000 of 36000) is a white line in the middle of the plot.
  const int xc = static_cast<int>(result.x0 + (result.x1 - result.x0) * 0.5f);
  const int y_empty = static_cast<int>(result.YToPixel(0.0, o)) - 20;
  bool cursor_found = false;
  for (int dx = -1; dx <= 1; ++dx) cursor_found |= testing::Px(img, xc + dx, y_empty)[0] > 200;
  EXPECT_TRUE(cursor_found);
}

// A threshold's value is written in the margin beside its line, as an axis
// tick (at the right end it had been over the data); without the legend the
// data under the plot's top left is free.
TEST(TimePlot, ThresholdValuesSitInTheMarginAndTheLegendCanBeLeftOut) {
  std::vector<float> y(1000, 0.9f);  // a series across the top left, where the legend would be
  TimeAxis axis;
  axis.SetLimit(1000);
  int64_t cursor = 999;
  const uint32_t thr_color = IM_COL32(255, 200, 0, 255), series_color = IM_COL32(40, 120, 255, 255);
  for (const bool legend : {true, false}) {
    PlotOptions o{.y_min = -1, .y_max = 1, .height_px = 200, .legend = legend};
    PlotResult result;
    cv::Mat img = RenderPlot(axis, cursor, {"velocity", y.data(), y.size(), series_color, 1.0f},
                             {"forward", 0.4, thr_color}, o, result);
    // The value "0.40": threshold-coloured pixels left of the plot at its line's height.
    const int y_thr = static_cast<int>(result.YToPixel(0.4, o));
    int in_margin = 0;
    for (int yy = y_thr - 8; yy <= y_thr + 8; ++yy)
      for (int x = 0; x < static_cast<int>(result.x0); ++x) in_margin += testing::Near(testing::Px(img, x, yy), 255, 200, 0, 60);
    EXPECT_GT(in_margin, 10) << "legend " << legend;
    int at_right_end = 0;  // above the line at the plot's right end, where the value had been
    for (int yy = y_thr - 16; yy < y_thr - 2; ++yy)
      for (int x = static_cast<int>(result.x1) - 40; x < static_cast<int>(result.x1) - 2; ++x)
        at_right_end += testing::Near(testing::Px(img, x, yy), 255, 200, 0, 60);
    EXPECT_EQ(at_right_end, 0);
    // The series at the top left: hidden by the legend's box with it, seen without.
    const int y_series = static_cast<int>(std::floor(result.YToPixel(0.9, o)));
    bool series_seen = false;
    for (int dy = -1; dy <= 1; ++dy)
      series_seen |= testing::Near(testing::Px(img, static_cast<int>(result.x0) + 30, y_series + dy), 40, 120, 255, 40);
    EXPECT_EQ(series_seen, !legend);
  }
}

TEST(TimePlot, WheelZoomsTheSharedAxisAndLeftDragMovesTheCursor) {
  std::vector<float> y(1000, 0.f);
  TimeAxis axis;
  axis.SetLimit(1000);
  int64_t cursor = 0;
  PlotResult result{};
  PlotOptions o{.height_px = 100};
  testing::RenderFrames(
      600, 140,
      [&] {
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(ImVec2(600, 140));
        ImGui::Begin("plot", nullptr, ImGuiWindowFlags_NoDecoration);
        PlotSeries s{"", y.data(), y.size()};
        result = TimePlot("p", axis, cursor, {&s, 1}, {}, o);
        ImGui::End();
      },
      5, [&](int i, InputFrame& in) {
        if (i >= 1) {
          in.mouse_x = result.x0 + (result.x1 - result.x0) * 0.75f;
          in.mouse_y = (result.y0 + result.y1) / 2;
        }
        if (i == 2) in.wheel = 1;
        in.mouse_down[0] = (i == 3 || i == 4);
      });
  EXPECT_LT(axis.span(), 1000);  // zoomed in
  // The cursor went to the frame under the mouse: 3/4 of the zoomed view.
  EXPECT_NEAR(static_cast<double>(cursor), axis.begin + 0.75 * axis.span(), 2.0);
}

// Zoomed in away from the current frame: no line, an arrow at the edge it is beyond.
TEST(TimePlot, ACursorOutsideTheViewIsAnArrowAtThatEdge) {
  std::vector<float> y(1000, -0.9f);
  TimeAxis axis;
  axis.SetLimit(1000);
  axis.Zoom(0, 0.1);  // frames 0-100
  ASSERT_LT(axis.end, 200);
  // Frame 0's centre lies left of a view that starts at 0.7: an arrow there, not an invisible line.
  TimeAxis shifted = axis;
  shifted.Pan(0.7);
  ASSERT_NEAR(shifted.begin, 0.7, 1e-9);
  for (const auto& [frame, view] : {std::pair<int64_t, TimeAxis>{500, axis}, {50, axis}, {0, shifted}}) {
    int64_t cursor = frame;
    PlotResult r{};
    cv::Mat img = testing::RenderFrames(600, 140, [&] {
      ImGui::SetNextWindowPos(ImVec2(0, 0));
      ImGui::SetNextWindowSize(ImVec2(600, 140));
      ImGui::Begin("plot", nullptr, ImGuiWindowFlags_NoDecoration);
      PlotSeries s{"", y.data(), y.size()};
      TimeAxis shown = view;
      r = TimePlot("p", shown, cursor, {&s, 1}, {}, PlotOptions{.height_px = 100});
      ImGui::End();
    });
    const int yc = static_cast<int>((r.y0 + r.y1) / 2);
    const bool arrow = testing::Px(img, static_cast<int>(r.x1) - 3, yc)[0] > 200;
    const bool left_arrow = testing::Px(img, static_cast<int>(r.x0) + 3, yc)[0] > 200;
    int line_px = 0;  // white pixels in the plot's row above the middle, edges left out
    for (int x = static_cast<int>(r.x0) + 10; x < static_cast<int>(r.x1) - 10; ++x)
      line_px += testing::Px(img, x, yc - 20)[0] > 200;
    if (frame == 500) {
      EXPECT_TRUE(arrow) << "frame 500 lies right of the view";
      EXPECT_EQ(line_px, 0);
    } else if (frame == 0) {
      EXPECT_TRUE(left_arrow) << "frame 0's centre lies left of the view";
    } else {
      EXPECT_FALSE(arrow);
      EXPECT_GE(line_px, 1) << "frame 50 is in view: its line";
    }
  }
}

TEST(TimePlot, HoverReadsEachSeriesAtTheFrameUnderTheMouse) {
  std::vector<float> raw(600), filtered(600);
  for (size_t k = 0; k < raw.size(); ++k) {
    raw[k] = 0.001f * k;
    filtered[k] = -0.002f * k;
  }
  const PlotSeries series[] = {{"raw", raw.data(), raw.size(), IM_COL32(120, 120, 130, 255)},
                               {"filtered", filtered.data(), filtered.size(), IM_COL32(80, 180, 255, 255)}};
  // The plot shows an episode that starts at video frame 1000 of a 60 fps video.
  const PlotOptions o{.height_px = 100, .y_unit = " rad/s", .frame_offset = 1000,
                      .time_of_frame_s = [](int64_t k) { return (1000 + k) / 60.0; }};
  const std::vector<ReadoutLine> lines = HoverReadout(series, 450, o);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].text, "frame 1450  24.17 s");
  EXPECT_EQ(lines[1].text, "raw       +0.450 rad/s");
  EXPECT_EQ(lines[2].text, "filtered  -0.900 rad/s");
  EXPECT_EQ(lines[2].color, series[1].color);
  EXPECT_EQ(HoverReadout(series, 600, o).size(), 1u) << "past the data: the heading alone";

  TimeAxis axis;
  axis.SetLimit(600);
  int64_t cursor = 0;
  PlotResult result{};
  cv::Mat img = testing::RenderFrames(
      600, 300,
      [&] {
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(ImVec2(600, 300));
        ImGui::Begin("plot", nullptr, ImGuiWindowFlags_NoDecoration);
        result = TimePlot("p", axis, cursor, series, {}, o);
        ImGui::End();
      },
      4, [&](int i, InputFrame& in) {
        if (i >= 1) {
          in.mouse_x = result.x0 + (result.x1 - result.x0) * 0.25f;
          in.mouse_y = (result.y0 + result.y1) / 2;
        }
      });
  EXPECT_NEAR(static_cast<double>(result.hover_frame), 150, 1.0);
  EXPECT_EQ(cursor, 0) << "hovering does not move the cursor";
  // The tooltip is drawn below the plot, beside the mouse, with the filtered
  // series' line in its colour.
  int tooltip_px = 0;
  for (int y = static_cast<int>(result.y1) + 2; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) tooltip_px += testing::Near(testing::Px(img, x, y), 80, 180, 255, 40);
  EXPECT_GT(tooltip_px, 20);
}

}  // namespace
}  // namespace egonav::ui
