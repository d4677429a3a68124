// Offscreen renders of the panels, checked pixel by pixel against the session.
#include <algorithm>
#include <cmath>
#include <memory>

#include <GLFW/glfw3.h>
#include <imgui.h>

#include "core/dataset/episodes.h"
#include "tests/test_support.h"
#include "tests/ui/gl_fixture.h"
#include "tests/ui/panel_harness.h"
#include "tests/ui/session_fixture.h"
#include "tests/ui/video_fixture.h"
#include "ui/app/app_state.h"
#include "ui/app/offscreen_app.h"
#include "ui/app/studio_app.h"
#include "ui/commands/session_commands.h"
#include "ui/gfx/palette.h"
#include "ui/gfx/theme.h"
#include "ui/timeline/timeline.h"

namespace egonav::ui {
namespace {

bool HasColour(const cv::Mat& img, int x, int y, uint32_t colour) {
  uint8_t r, g, b;
  ColorToRgb(colour, r, g, b);
  return testing::Near(testing::Px(img, x, y), r, g, b, 6);
}

struct TimelineHarness {
  AppState app;
  Timeline timeline;
  TimelineLayout layout;
  cv::Mat Render(int frames = 2, const std::function<void(int, InputFrame&)>& input = {}) {
    return testing::RenderFrames(
        1000, 300,
        [&] {
          ImGui::SetNextWindowPos(ImVec2(0, 0));
          ImGui::SetNextWindowSize(ImVec2(1000, 300));
          ImGui::Begin("strip", nullptr, ImGuiWindowFlags_NoDecoration);
          app.Refresh();
          layout = timeline.Draw(app);
          ImGui::End();
        },
        frames, input);
  }
  float X(double pos) const { return app.view.axis.ToPixel(pos, layout.x0, layout.x1 - layout.x0); }
  // The middle of the lane called `name` (after a Render); -1 if there is none.
  float LaneY(const std::string& name) const {
    for (size_t i = 0; i < timeline.lanes().size(); ++i)
      if (timeline.lanes()[i]->Name() == name) return (layout.lanes[i].y0 + layout.lanes[i].y1) / 2;
    return -1;
  }
  // A left-button drag at height y from xa to xb over 8 UI frames: pressed on
  // frame 1, moved on 2-6, released on 7; `during(i)` runs before frame i.
  void Drag(float y, float xa, float xb, const std::function<void(int)>& during = {}) {
    Render(8, [&](int i, InputFrame& in) {
      in.mouse_y = y;
      in.mouse_x = i <= 1 ? xa : std::min(xb, xa + (xb - xa) * (i - 1) / 5.0f);
      in.mouse_down[0] = i >= 1 && i <= 6;
      if (during) during(i);
    });
  }
};

TEST(ActionStrip, FinalLaneShowsLabelColoursAtTheirFrames) {
  TimelineHarness h;
  Document doc;
  doc.session = testing::MakeSession();
  doc.session.corrections.push_back({{400, 450}, testing::kBackRight});
  h.app.SetDocument(std::move(doc));
  cv::Mat img = h.Render();
  const auto& lane = h.layout.lanes[0];
  const int y = static_cast<int>((lane.y0 + lane.y1) / 2);
  const auto& labels = h.app.derived.labels;
  for (int pos : {50, 150, 260, 300, 425, 470, 560}) {
    const int x = static_cast<int>(h.X(pos + 0.5));
    EXPECT_TRUE(HasColour(img, x, y, ActionColor(labels[pos].Index())))
        << "frame " << pos << " label " << motion::ToString(labels[pos]) << " pixel " << testing::Px(img, x, y);
  }
  EXPECT_TRUE(HasColour(img, static_cast<int>(h.X(425.5)), y, ActionColor(testing::kBackRight.Index())));
  EXPECT_TRUE(HasColour(img, static_cast<int>(h.X(260.5)), y, ActionColor(testing::kForwardLeft.Index())));
  // The corrections lane is empty except where the correction is.
  const auto& manual = h.layout.lanes[1];
  const int ym = static_cast<int>((manual.y0 + manual.y1) / 2);
  EXPECT_TRUE(HasColour(img, static_cast<int>(h.X(425.5)), ym, ActionColor(testing::kBackRight.Index())));
  EXPECT_FALSE(HasColour(img, static_cast<int>(h.X(150.5)), ym, ActionColor(testing::kForward.Index())));
}

TEST(ActionStrip, MousePaintStrokeIsOneCorrectionAndOneUndoEntry) {
  TimelineHarness h;
  Document doc;
  doc.session = testing::MakeSession();
  h.app.SetDocument(std::move(doc));
  h.app.view.tool = Tool::kPaint;
  h.app.view.paint_action = testing::kStop.Index();
  h.Render(1);  // layout
  h.Drag(h.LaneY("final"), h.X(100.5), h.X(180.5));
  ASSERT_EQ(h.app.doc->undo.size(), 1u);
  ASSERT_EQ(h.app.doc->session.corrections.size(), 1u);
  const auto r = h.app.doc->session.corrections[0].range;
  EXPECT_NEAR(static_cast<double>(r.begin), 100, 1);
  EXPECT_NEAR(static_cast<double>(r.end), 181, 1);
  EXPECT_EQ(h.app.doc->session.FinalAction(140), testing::kStop);
  h.app.Undo();
  EXPECT_TRUE(h.app.doc->session.corrections.empty());
}

// The boundary a split made is dragged in the episodes lane: both episodes
// follow it, as one undoable edit, and the playhead stays where it was.
TEST(ActionStrip, DraggingASplitBoundaryMovesBothEpisodes) {
  TimelineHarness h;
  Document doc;
  doc.session = testing::MakeSession();
  h.app.SetDocument(std::move(doc));
  h.app.Do(SplitEpisode(h.app.doc->session, 0, 300));
  ASSERT_EQ(h.app.doc->session.episodes.size(), 2u);
  const int64_t end = h.app.doc->session.episodes[1].range.end;
  h.app.SetFrame(50);
  h.Render(1);  // layout
  const float y = h.LaneY("episodes");
  ASSERT_GE(y, 0);
  h.Drag(y, h.X(300) + 1, h.X(360));
  const auto& episodes = h.app.doc->session.episodes;
  EXPECT_NEAR(static_cast<double>(episodes[0].range.end), 360, 1);
  EXPECT_EQ(episodes[1].range.begin, episodes[0].range.end);
  EXPECT_EQ(episodes[1].range.end, end);
  EXPECT_EQ(h.app.view.frame, 50) << "dragging an edge does not scrub";
  EXPECT_EQ(h.app.doc->undo.size(), 2u) << "the split, then the move";
  h.app.Undo();
  EXPECT_EQ(h.app.doc->session.episodes[0].range.end, 300);
  EXPECT_EQ(h.app.doc->session.episodes[1].range.begin, 300);
}

// An undo in the middle of a drag (the split it moves is gone) ends the drag
// without an edit; an edge scrolled out of view cannot be grabbed from under
// the lane names.
TEST(ActionStrip, EdgeDragsEndWithoutAnEditWhenTheEdgeIsGoneOrOutOfView) {
  TimelineHarness h;
  Document doc;
  doc.session = testing::MakeSession();
  h.app.SetDocument(std::move(doc));
  h.app.Do(SplitEpisode(h.app.doc->session, 0, 300));
  h.Render(1);
  const float y = h.LaneY("episodes");
  ASSERT_GE(y, 0);
  h.Drag(y, h.X(300) + 1, h.X(360), [&](int i) {
    if (i == 3) h.app.Undo();
  });
  ASSERT_EQ(h.app.doc->session.episodes.size(), 1u);
  EXPECT_EQ(h.app.doc->session.episodes[0].range, (dataset::FrameRange{0, 600}));
  EXPECT_EQ(h.app.doc->undo.applied(), 0u) << "no edit after the undo";
  EXPECT_EQ(h.app.error_message, "") << "the drag ended quietly, not with a failed edit";
  h.app.Redo();  // the split again
  ASSERT_EQ(h.app.doc->session.episodes.size(), 2u);
  h.app.view.axis.begin = 400;  // zoomed in past the edge at 300
  h.app.view.axis.end = 600;
  h.Render(1);
  h.Drag(y, h.layout.x0 - 20, h.X(450));  // pressed under the lane names
  EXPECT_EQ(h.app.doc->session.episodes[0].range.end, 300) << "the hidden edge stayed where it was";
}

// An edit that cannot be made (the Episodes tab's "split at cursor" with the
// cursor on the episode's first frame) is an error shown to the user; it had
// been thrown out of the UI frame, which ended the studio.
TEST(Studio, AnEditThatCannotBeMadeIsShownNotThrown) {
  AppState app;
  Document doc;
  doc.session = testing::MakeSession();
  app.SetDocument(std::move(doc));
  EXPECT_NO_THROW(app.Do([&] { return SplitEpisode(app.doc->session, 0, 0); }));
  EXPECT_NE(app.error_message.find("cannot split at frame 0"), std::string::npos) << app.error_message;
  EXPECT_EQ(app.doc->undo.size(), 0u);
}

// The keys the help lists beyond labelling: episodes, playback speed, all
// overlays, quit.
TEST(Studio, KeysStepEpisodesSpeedAndOverlays) {
  egonav::testing::TempDir dir;
  testing::WriteTestVideo(dir / "walk.avi", 600);
  testing::SyntheticSpec spec;
  spec.video_path = (dir / "walk.avi").string();
  AppState state;
  Document doc;
  doc.session = testing::MakeSession(spec);
  state.SetDocument(std::move(doc));
  ASSERT_NO_THROW(state.doc->Do(SplitEpisode(state.doc->session, 0, 300)));
  OffscreenStudio studio(state, 1280, 800);
  studio.Render(2);
  auto press = [&](int key, bool ctrl = false) {
    studio.Render(2, [&](int i, InputFrame& in) {
      if (i == 0) in.keys_down = {key}, in.ctrl = ctrl;
    });
  };
  press(GLFW_KEY_PAGE_DOWN);
  EXPECT_EQ(state.view.episode, 1u);
  EXPECT_EQ(state.view.frame, 300) << "the second episode's first frame";
  press(GLFW_KEY_PAGE_DOWN);
  EXPECT_EQ(state.view.episode, 1u) << "the last stays";
  press(GLFW_KEY_PAGE_UP);
  EXPECT_EQ(state.view.episode, 0u);
  EXPECT_EQ(state.view.frame, 0);
  press(GLFW_KEY_RIGHT_BRACKET);
  EXPECT_EQ(state.view.speed, 2.0);
  press(GLFW_KEY_LEFT_BRACKET);
  press(GLFW_KEY_LEFT_BRACKET);
  EXPECT_EQ(state.view.speed, 0.5);
  state.view.show_outliers = false;  // the user's choice of layers
  press(GLFW_KEY_O);
  EXPECT_FALSE(state.view.show_keypoints || state.view.show_matches || state.view.show_outliers ||
               state.view.show_horizon || state.view.show_vo_status);
  press(GLFW_KEY_O);
  EXPECT_TRUE(state.view.show_keypoints && state.view.show_matches && state.view.show_horizon &&
              state.view.show_vo_status);
  EXPECT_FALSE(state.view.show_outliers) << "the layers that were on come back, not every one";
  press(GLFW_KEY_Q, true);
  EXPECT_TRUE(state.confirm_close) << "the split is unsaved: asks first";
  EXPECT_FALSE(state.quit);
}

TEST(Studio, FullUiShowsTheVideoFrameAndKeysLabelTheSelection) {
  egonav::testing::TempDir dir;
  const auto video = dir / "walk.avi";
  testing::WriteTestVideo(video, 600);
  testing::SyntheticSpec spec;
  spec.video_path = video.string();
  AppState state;
  state.wait_for_frames = true;
  Document doc;
  doc.session = testing::MakeSession(spec);
  doc.path = dir / "session.json";
  state.SetDocument(std::move(doc));
  state.view.show_keypoints = state.view.show_matches = state.view.show_outliers = state.view.show_horizon = false;
  state.view.show_vo_status = false;
  state.SetFrame(30);
  OffscreenStudio studio(state, 1280, 800);
  cv::Mat img = studio.Render(3);
  // The video picture shows frame 30's flat colour in its (untextured) top-left corner.
  const cv::Scalar c = testing::FrameColour(30);
  const auto& g = state.geometry;
  ASSERT_GT(g.video_x1 - g.video_x0, 100);
  const int cx = static_cast<int>(g.video_x0) + 4, cy = static_cast<int>(g.video_y0) + 4;
  EXPECT_TRUE(testing::Near(testing::Px(img, cx, cy), static_cast<int>(c[2]), static_cast<int>(c[1]), static_cast<int>(c[0]), 20))
      << testing::Px(img, cx, cy);
  // Select 200-260 and press '5' (stop_straight in the numpad layout), then Delete on part of it.
  state.view.selection = dataset::FrameRange{200, 260};
  studio.Render(2, [](int i, InputFrame& in) {
    if (i == 0) in.keys_down = {GLFW_KEY_5};
  });
  EXPECT_EQ(state.doc->session.FinalAction(230), testing::kStop);
  EXPECT_TRUE(state.doc->dirty());
  state.view.selection = dataset::FrameRange{240, 260};
  studio.Render(2, [](int i, InputFrame& in) {
    if (i == 0) in.keys_down = {GLFW_KEY_DELETE};
  });
  EXPECT_EQ(state.doc->session.SourceOf(250), dataset::LabelSource::kAutomatic);
  // Ctrl+S saves; Ctrl+Z undoes.
  studio.Render(2, [](int i, InputFrame& in) {
    if (i == 0) {
      in.keys_down = {GLFW_KEY_S};
      in.ctrl = true;
    }
  });
  EXPECT_FALSE(state.doc->dirty());
  EXPECT_TRUE(std::filesystem::exists(dir / "session.json"));
  studio.Render(2, [](int i, InputFrame& in) {
    if (i == 0) {
      in.keys_down = {GLFW_KEY_Z};
      in.ctrl = true;
    }
  });
  EXPECT_EQ(state.doc->session.SourceOf(250), dataset::LabelSource::kManual);
  // A digit held down for half a second auto-repeats: one correction, one
  // undo step (each repeat had added both).
  const size_t steps = state.doc->undo.applied(), corrections = state.doc->session.corrections.size();
  state.view.selection = dataset::FrameRange{400, 420};
  studio.Render(32, [](int i, InputFrame& in) {
    if (i < 30) in.keys_down = {GLFW_KEY_1};
  });
  EXPECT_EQ(state.doc->session.FinalAction(410), (motion::Action{motion::Linear::kBackward, motion::Angular::kLeft})) << "1: backward_left (numpad layout)";
  EXPECT_EQ(state.doc->session.corrections.size(), corrections + 1);
  EXPECT_EQ(state.doc->undo.applied(), steps + 1);
  EXPECT_FALSE(state.doc->undo.InGroup()) << "the edit ended with the key";
  state.Undo();
  EXPECT_EQ(state.doc->session.corrections.size(), corrections);

  // Held while playing, it labels every frame played, as one correction:
  // key repeats come every 3 UI frames, and only the repeats' frames had been
  // painted (a comb of 16 one-frame corrections over a second). Here playback
  // moves 12 frames a UI frame (4x on a slow frame), more than a step.
  state.view.selection.reset();
  state.SetFrame(100);
  state.view.playing = true;
  studio.Render(24, [&](int i, InputFrame& in) {
    if (i < 22) in.keys_down = {GLFW_KEY_KP_8};
    if (i > 0 && i <= 20) state.Tick(12 / state.fps());
  });
  state.view.playing = false;
  EXPECT_EQ(state.doc->session.corrections.size(), corrections + 1);
  const dataset::LabelCorrection& held = state.doc->session.corrections.back();
  EXPECT_EQ(held.range.begin, 100);
  EXPECT_EQ(held.range.end, 100 + 12 * 20 + 1);
  for (int64_t f = 100; f <= 100 + 12 * 20; ++f)
    ASSERT_EQ(state.doc->session.SourceOf(f), dataset::LabelSource::kManual) << "frame " << f;
  EXPECT_EQ(state.doc->undo.applied(), steps + 1) << "one undo step";
  // A jump while it is held (a click on the timeline, End, N) does not label
  // the frames jumped over, paused or playing.
  for (const bool playing : {false, true}) {
    state.Undo();
    state.SetFrame(100);
    state.view.playing = playing;
    studio.Render(6, [&](int i, InputFrame& in) {
      if (i < 5) in.keys_down = {GLFW_KEY_KP_8};
      if (playing && i > 0) state.Tick(1 / state.fps());
      if (i == 2) state.SetFrame(200);
    });
    state.view.playing = false;
    EXPECT_EQ(state.doc->session.SourceOf(150), dataset::LabelSource::kAutomatic) << "playing " << playing;
    EXPECT_EQ(state.doc->session.SourceOf(100), dataset::LabelSource::kManual) << "playing " << playing;
    EXPECT_EQ(state.doc->session.SourceOf(200), dataset::LabelSource::kManual) << "playing " << playing;
  }
}

// The studio over a 120-frame test video at `ui_scale` in a `width` x
// `height` window, its layout settled (4 frames rendered).
struct StudioAtSize {
  egonav::testing::TempDir dir;
  AppState state;
  std::unique_ptr<OffscreenStudio> studio;
  StudioAtSize(float ui_scale, int width, int height) {
    testing::OpenVideoSession(state, dir.path(), testing::TestVideoSpec(dir / "walk.avi", 120));
    state.SetUiScale(ui_scale);
    studio = std::make_unique<OffscreenStudio>(state, width, height);
    studio->Render(4);
  }
};

// A laptop screen at 125 % (1366x768): too short for the timeline's usual
// share, it gets what it takes with the smallest plots, legend included, and
// the video keeps over a quarter (the legend had been cut off, the video given 45 %).
TEST(Studio, AShortWindowFitsTheWholeTimeline) {
  const StudioAtSize s(1.25f, 1366, 768);
  const UiGeometry& g = s.state.geometry;
  ASSERT_GT(g.timeline_min_content_h, 0);
  const float status_h = ImGui::GetFontSize() + Px(12), top = ImGui::GetFrameHeight();
  const float timeline_h = 768 - status_h - g.timeline_y0;
  EXPECT_GE(timeline_h, g.timeline_min_content_h + ImGui::GetFrameHeight() + 2 * ImGui::GetStyle().WindowPadding.y);
  EXPECT_GT(g.timeline_y0 - top, 0.25f * (768 - top - status_h));
  EXPECT_TRUE(g.signal_plots_shown);
}

// Shorter still (1280x720 at 150 %), the signal plots give way to the action
// strip, which had been below the panel, behind its scroll bar.
TEST(Studio, AVeryShortWindowKeepsTheActionStripInSight) {
  const StudioAtSize s(1.5f, 1280, 720);
  const UiGeometry& g = s.state.geometry;
  EXPECT_FALSE(g.signal_plots_shown);
  const float status_h = ImGui::GetFontSize() + Px(12);
  EXPECT_LT(g.strip_y0 + 0.15f * 720, 720 - status_h) << "the ruler and the final and manual lanes show";
}

// The review queue comes first in its tab, under the warnings: in a
// 1600x900 window it had been below the histograms, out of sight.
TEST(Studio, ReviewQueueIsInSightInTheReviewTab) {
  AppState state;
  Document doc;
  doc.session = testing::MakeSession();
  doc.session.warnings = {"motion: a long warning of the kind a head-worn camera gives, which wraps over lines",
                          "video: another"};
  for (int k = 100; k < 112; ++k) doc.session.frames[k].vo.status = vo::FrameStatus::kFailed;
  state.SetDocument(std::move(doc));
  state.view.side_tab = "Review";
  OffscreenStudio studio(state, 1600, 900);
  studio.Render(3);
  ASSERT_FALSE(state.geometry.review_rows.empty());
  EXPECT_LT(state.geometry.review_rows.front(), state.geometry.timeline_y0) << "above the Timeline, in the tab";
}

// The VO status rows end the Review tab: under a queue of a few items and
// the gaze line, in a 1600x1000 window the last of them ("failed") had
// needed a scroll.
TEST(Studio, EveryVoStatusIsInSightInTheReviewTab) {
  AppState state;
  Document doc;
  doc.session = testing::MakeSession();
  doc.session.gaze_off_path_median_deg = 8.7;
  doc.session.episodes[0].instruction.clear();
  for (int k = 100; k < 112; ++k) doc.session.frames[k].vo.status = vo::FrameStatus::kFailed;
  state.SetDocument(std::move(doc));
  state.view.side_tab = "Review";
  OffscreenStudio studio(state, 1600, 1000);
  studio.Render(3);
  ASSERT_GE(state.geometry.review_rows.size(), 2u);
  EXPECT_GT(state.geometry.vo_status_rows_y1, 0);
  EXPECT_LT(state.geometry.vo_status_rows_y1, state.geometry.timeline_y0) << "above the Timeline, in the tab";
}

// The v and w plots are scaled to what the signals reach: the filtered
// signal's extreme, or the clipped one's 99th percentile (a few spikes held
// at the clip limit do not set the scale, more than 1 % do).
TEST(Studio, PlotsAreScaledToWhatTheSignalsReach) {
  for (const int spikes : {5, 8}) {
    AppState state;
    Document doc;
    doc.session = testing::MakeSession();  // 600 frames
    ASSERT_EQ(doc.session.frames.size(), 600u);
    for (size_t k = 0; k < doc.session.frames.size(); ++k) {
      motion::FrameSignals& f = doc.session.frames[k].signals;
      f.w_filtered = k % 2 ? 0.2 : -0.2;
      f.w_clipped = static_cast<int>(k) < spikes ? -1.8 : 0.1;
    }
    state.SetDocument(std::move(doc));
    state.Refresh();
    EXPECT_NEAR(state.derived.w_reach, spikes == 5 ? 0.2 : 1.8, 1e-6) << spikes << " spikes";
  }
}

// With the 'path' yaw source a turn on the spot needs its own rate; the w
// plot draws that threshold beside the walking one, and neither without it.
TEST(Studio, WPlotDrawsTheTurnInPlaceThreshold) {
  auto in_place_pixels = [](motion::YawSource source) {
    AppState state;
    Document doc;
    doc.session = testing::MakeSession();
    doc.session.motion.yaw_source = source;
    doc.session.motion.turn_threshold = 0.3;
    doc.session.motion.in_place_turn_threshold_rad_s = 0.8;
    state.SetDocument(std::move(doc));
    OffscreenStudio studio(state, 1280, 800);
    cv::Mat img = studio.Render(3);
    int n = 0;  // the modal asking for the missing video dims the colour by a tenth
    for (int y = img.rows / 2; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) n += testing::Near(testing::Px(img, x, y), 54, 180, 162, 14);
    return n;
  };
  EXPECT_GT(in_place_pixels(motion::YawSource::kPath), 1000) << "two lines across the w plot";
  EXPECT_LT(in_place_pixels(motion::YawSource::kCamera), 50);
}

TEST(Studio, MissingVideoAndCloseWithUnsavedChangesAsk) {
  AppState state;
  Document doc;
  doc.session = testing::MakeSession();  // video path does not exist
  state.SetDocument(std::move(doc));
  EXPECT_TRUE(state.video_missing);
  state.PaintFrames({0, 10}, testing::kStop.Index());
  OffscreenStudio studio(state, 1000, 700);
  studio.app().RequestClose();
  EXPECT_TRUE(state.confirm_close);
  EXPECT_FALSE(state.quit);
  studio.Render(2);
  EXPECT_TRUE(state.doc.has_value());
}

// In a short window the video row is small; dragging the Timeline's title
// bar down gives the picture height, a double click gives the layout back.
TEST(Studio, DraggingTheTimelineTitleBarResizesTheVideo) {
  AppState state;
  testing::OpenTestSessionWithoutVideo(state);
  OffscreenStudio studio(state, 1280, 420);
  studio.Render(3);
  const float picture_h0 = state.geometry.video_y1 - state.geometry.video_y0;
  const float bar = state.geometry.timeline_y0 + 6;
  ASSERT_GT(bar, 6);
  // Pressed on frame 1, moved down 100 px over frames 2-6, released on frame 7.
  studio.Render(8, [&](int i, InputFrame& in) {
    in.mouse_x = 900;
    in.mouse_y = bar + 20.0f * std::clamp(i - 1, 0, 5);
    in.mouse_down[0] = i >= 1 && i <= 6;
  });
  studio.Render(2);
  EXPECT_GT(state.view.top_share, 0);
  EXPECT_NEAR(state.geometry.timeline_y0, bar - 6 + 100, 1.5);
  const float picture_h1 = state.geometry.video_y1 - state.geometry.video_y0;
  EXPECT_GT(picture_h1, picture_h0 + 80) << "the picture is height-bound here";
  // Dragged up to the menu, the video keeps its toolbar and a picture.
  studio.Render(8, [&](int i, InputFrame& in) {
    in.mouse_x = 900;
    in.mouse_y = i <= 1 ? state.geometry.timeline_y0 + 6 : 0;
    in.mouse_down[0] = i >= 1 && i <= 6;
  });
  EXPECT_GT(state.geometry.video_y1 - state.geometry.video_y0, 20);
  // A double click on the title bar: automatic again.
  const float bar2 = state.geometry.timeline_y0 + 6;
  studio.Render(6, [&](int i, InputFrame& in) {
    in.mouse_x = 900;
    in.mouse_y = bar2;
    in.mouse_down[0] = i == 1 || i == 3;
  });
  studio.Render(2);
  EXPECT_EQ(state.view.top_share, 0);
  EXPECT_NEAR(state.geometry.video_y1 - state.geometry.video_y0, picture_h0, 1);
}

// In a narrow window the overlay toggles are one button with a list, so the
// picture keeps their row; in a wide one they are a row of checkboxes.
TEST(Studio, NarrowWindowPutsTheOverlayTogglesInAList) {
  AppState state;
  testing::OpenTestSessionWithoutVideo(state);
  {
    OffscreenStudio wide(state, 1280, 800);
    wide.Render(3);
    EXPECT_EQ(state.geometry.overlays_button_x, 0);
  }
  OffscreenStudio narrow(state, 640, 480);
  narrow.Render(3);
  const float x = state.geometry.overlays_button_x, y = state.geometry.overlays_button_y;
  ASSERT_GT(x, 0);
  ASSERT_TRUE(state.view.show_keypoints);
  // The list opens where the button was clicked; its first row is "keypoints".
  narrow.Render(4, testing::ClickAt(x, y));
  const float row = ImGui::GetFrameHeight(), pad = ImGui::GetStyle().WindowPadding.x;
  narrow.Render(4, testing::ClickAt(x + pad + row / 2, y + ImGui::GetStyle().WindowPadding.y + row / 2));
  EXPECT_FALSE(state.view.show_keypoints);
  EXPECT_TRUE(state.view.show_matches);
}

// The Episodes tab edits the episode under the playhead: seeking into
// another episode selects it (split and trim had stayed greyed out for it).
TEST(Studio, SelectedEpisodeFollowsThePlayhead) {
  AppState state;
  Document doc;
  doc.session = testing::MakeSession();
  doc.session.episodes = dataset::SplitEpisode(doc.session, doc.session.episodes[0].id, 300);
  state.SetDocument(std::move(doc));
  state.view.episode = 0;
  state.SetFrame(400);
  state.Refresh();
  EXPECT_EQ(state.view.episode, 1u);
  state.SelectEpisode(0);  // chosen (the review queue, overlapping episodes): stays while the playhead does not move
  state.Refresh();
  EXPECT_EQ(state.view.episode, 0u);
  state.SetFrame(100);
  state.Refresh();
  EXPECT_EQ(state.view.episode, 0u);
  // Text being typed for ep000 is committed into ep000 before the tab shows
  // ep001 (played into it, it had been written into ep001).
  std::string committed_for;
  state.commit_pending_edit = [&] { committed_for = state.doc->session.episodes[state.view.episode].id; };
  state.SetFrame(400);
  state.Refresh();
  EXPECT_EQ(committed_for, state.doc->session.episodes[0].id);
  EXPECT_EQ(state.view.episode, 1u);
  // An episode gone by an undo: the one under the playhead, without a move.
  state.view.episode = 7;
  state.Refresh();
  EXPECT_EQ(state.view.episode, 1u);
  // A pending edit never reaches the next document.
  bool ran = false;
  state.commit_pending_edit = [&] { ran = true; };
  Document next;
  next.session = testing::MakeSession();
  state.SetDocument(std::move(next));
  EXPECT_FALSE(ran);
  EXPECT_FALSE(state.commit_pending_edit);
}

// Nothing acts on the session behind the Files window (a digit had painted
// labels), Escape closes it, and it fits a window smaller than itself.
TEST(Studio, ShortcutsWaitWhileTheFilesWindowIsOpen) {
  AppState state;
  testing::OpenTestSessionWithoutVideo(state);
  state.SetFrame(30);
  OffscreenStudio studio(state, 320, 240);
  studio.Render(2, [](int i, InputFrame& in) {
    if (i == 0) {
      in.ctrl = true;
      in.keys_down = {GLFW_KEY_O};
    }
  });
  const motion::Action before = state.doc->session.FinalAction(30);
  studio.Render(3, [](int i, InputFrame& in) {
    if (i == 0) in.keys_down = {GLFW_KEY_5};
    if (i == 1) in.keys_down = {GLFW_KEY_RIGHT};
  });
  EXPECT_EQ(state.doc->session.FinalAction(30), before);
  EXPECT_EQ(state.view.frame, 30);
  EXPECT_FALSE(state.doc->dirty());
  // Escape closes it; then the keys work again.
  studio.Render(2, [](int i, InputFrame& in) {
    if (i == 0) in.keys_down = {GLFW_KEY_ESCAPE};
  });
  studio.Render(2, [](int i, InputFrame& in) {
    if (i == 0) in.keys_down = {GLFW_KEY_RIGHT};
  });
  EXPECT_EQ(state.view.frame, 31);
}

// Text being typed is saved by Ctrl+S and counts as an unsaved change when
// the window closes (it had been committed only when the box lost focus).
TEST(Studio, PendingInstructionEditIsSavedAndAskedAbout) {
  egonav::testing::TempDir dir;
  AppState state;
  Document doc;
  doc.session = testing::MakeSession();
  doc.path = dir / "s.json";
  state.SetDocument(std::move(doc));
  state.Save();
  bool committed = false;
  state.commit_pending_edit = [&] {
    committed = true;
    state.Do(SetInstruction(state.doc->session, 0, "Typed, not yet committed."));
  };
  StudioApp app(state);
  app.RequestClose();
  EXPECT_TRUE(committed);
  EXPECT_TRUE(state.confirm_close) << "the typed text is an unsaved change";
  EXPECT_FALSE(state.quit);
  state.commit_pending_edit = [&] { state.Do(SetInstruction(state.doc->session, 0, "Typed again.")); };
  state.Save();
  EXPECT_EQ(dataset::LoadSession(dir / "s.json").episodes[0].instruction, "Typed again.");
  EXPECT_FALSE(state.commit_pending_edit);
}

}  // namespace
}  // namespace egonav::ui
