// Trajectory, review and history panels rendered alone offscreen, checked
// against the session pixel by pixel and driven with the mouse.
#include <algorithm>
#include <cmath>

#include <GLFW/glfw3.h>

#include "core/dataset/episodes.h"
#include "core/motion/motion_options.h"
#include "core/util/atomic_file.h"
#include "tests/test_support.h"
#include "tests/ui/panel_harness.h"
#include "tests/ui/session_fixture.h"
#include "ui/commands/session_commands.h"
#include "ui/gfx/theme.h"
#include "ui/timeline/lanes.h"

namespace egonav::ui {
namespace {
namespace fs = std::filesystem;


struct PanelFixture {
  AppState state;
  std::unique_ptr<OffscreenStudio> studio;
  explicit PanelFixture(dataset::Session s, int width_px = 800, int height_px = 600) {
    Document doc;
    doc.session = std::move(s);
    state.SetDocument(std::move(doc));
    state.video_missing = false;
    studio = std::make_unique<OffscreenStudio>(state, width_px, height_px);
  }
  cv::Mat Render(const std::string& panel, int frames = 2, const std::function<void(int, InputFrame&)>& input = {}) {
    return studio->Render(frames, input, panel);
  }
};

TEST(TrajectoryPanel, PathsAndCurrentFrameMarkerAtTheirPixels) {
  dataset::Session s = testing::MakeSession();
  // A world whose origin is not the first camera: the paths must still start together.
  for (auto& frame : s.frames) frame.world_from_cam.pretranslate(Eigen::Vector3d(1.5, 0.0, 2.0));
  PanelFixture f(std::move(s));
  f.state.SetFrame(250);
  cv::Mat img = f.Render("Trajectory");
  const auto& uni = f.state.derived.path_unicycle;
  const PlanMap& map = f.state.geometry.trajectory_unicycle;
  float x, y;
  // The unicycle path is drawn through its samples (on top of the VO path).
  for (int k : {40, 150, 300, 420}) {
    map.ToScreen(uni[k][0], uni[k][1], x, y);
    EXPECT_TRUE(testing::ColourNear(img, x, y, theme::kUnicyclePath, 1)) << "frame " << k << " at " << x << "," << y;
  }
  // Both paths start at one point, and VO is drawn at the unicycle's length.
  const auto& vo = f.state.derived.path_vo;
  const PlanMap& vo_map = f.state.geometry.trajectory_vo;
  float ux, uy, vx, vy;
  map.ToScreen(uni[0][0], uni[0][1], ux, uy);
  vo_map.ToScreen(vo[0][0], vo[0][1], vx, vy);
  EXPECT_NEAR(ux, vx, 0.5);
  EXPECT_NEAR(uy, vy, 0.5);
  auto screen_length = [](const std::vector<std::array<double, 2>>& pts, const PlanMap& m) {
    double length = 0;
    float x0, y0, x1, y1;
    for (size_t k = 1; k < pts.size(); ++k) {
      m.ToScreen(pts[k - 1][0], pts[k - 1][1], x0, y0);
      m.ToScreen(pts[k][0], pts[k][1], x1, y1);
      length += std::hypot(x1 - x0, y1 - y0);
    }
    return length;
  };
  EXPECT_NEAR(screen_length(vo, vo_map), screen_length(uni, map), 1e-3 * screen_length(uni, map));
  // Walking forward goes up the screen; the left turn bends the path left.
  float x0, y0, x1, y1, x2, y2;
  map.ToScreen(uni[0][0], uni[0][1], x0, y0);
  map.ToScreen(uni[199][0], uni[199][1], x1, y1);
  map.ToScreen(uni[479][0], uni[479][1], x2, y2);
  EXPECT_LT(y1, y0 - 50);
  EXPECT_NEAR(x1, x0, 2);
  EXPECT_LT(x2, x1 - 20);
  // Current-frame marker: filled dot ringed in white, and it follows the cursor.
  map.ToScreen(uni[250][0], uni[250][1], x, y);
  EXPECT_TRUE(testing::HasColour(img, static_cast<int>(x), static_cast<int>(y), theme::kUnicyclePath));
  EXPECT_TRUE(testing::ColourNear(img, x + 7, y, IM_COL32(255, 255, 255, 255), 1, 40));
  f.state.SetFrame(60);
  img = f.Render("Trajectory");
  EXPECT_FALSE(testing::ColourNear(img, x + 7, y, IM_COL32(255, 255, 255, 255), 1, 40)) << "marker left frame 250";
  map.ToScreen(uni[60][0], uni[60][1], x, y);
  EXPECT_TRUE(testing::ColourNear(img, x + 7, y, IM_COL32(255, 255, 255, 255), 1, 40));
}

// The plan is driven with the mouse: a click on a path goes to that frame,
// the wheel zooms about the mouse, a drag pans, a double-click fits again.
TEST(TrajectoryPanel, ClickGoesToTheFrameAndWheelZoomsAboutTheMouse) {
  PanelFixture f(testing::MakeSession());
  f.Render("Trajectory");
  const auto& uni = f.state.derived.path_unicycle;
  const PlanMap fitted = f.state.geometry.trajectory_unicycle;
  float x, y;
  fitted.ToScreen(uni[150][0], uni[150][1], x, y);
  auto click = [&](float cx, float cy, bool twice = false) {
    f.Render("Trajectory", twice ? 6 : 3, [&](int i, InputFrame& in) {
      in.mouse_x = cx, in.mouse_y = cy;
      in.mouse_down[0] = i == 1 || (twice && i == 3);
    });
  };
  click(x, y);
  EXPECT_NEAR(static_cast<double>(f.state.view.frame), 150, 3) << "the frame of the point clicked";
  // Two notches up at that point: larger, and the point stays under the mouse.
  f.Render("Trajectory", 2, [&](int i, InputFrame& in) {
    in.mouse_x = x, in.mouse_y = y;
    in.wheel = i == 0 ? 2.0f : 0.0f;
  });
  const PlanMap zoomed = f.state.geometry.trajectory_unicycle;
  EXPECT_NEAR(zoomed.scale_px, fitted.scale_px * 1.5625, 1e-6 * fitted.scale_px);
  float zx, zy;
  zoomed.ToScreen(uni[150][0], uni[150][1], zx, zy);
  EXPECT_NEAR(zx, x, 1.0);
  EXPECT_NEAR(zy, y, 1.0);
  // A drag pans by as much as the mouse moved, and does not seek.
  f.state.SetFrame(10);
  f.Render("Trajectory", 6, [&](int i, InputFrame& in) {
    in.mouse_x = x + 8.0f * static_cast<float>(std::min(i, 4)), in.mouse_y = y;
    in.mouse_down[0] = i >= 1 && i <= 4;
  });
  const PlanMap panned = f.state.geometry.trajectory_unicycle;
  EXPECT_NEAR(panned.center_x - zoomed.center_x, 24.0, 1.5) << "three moves of 8 px while held";
  EXPECT_EQ(f.state.view.frame, 10) << "a drag is no click";
  f.state.geometry.trajectory_unicycle.ToScreen(uni[40][0], uni[40][1], x, y);  // on the path as drawn now
  click(x, y, true);  // double-click: fitted again, the playhead where it was
  EXPECT_EQ(f.state.view.frame, 10) << "its first click's seek is undone";
  EXPECT_NEAR(f.state.geometry.trajectory_unicycle.scale_px, fitted.scale_px, 1e-9);
  EXPECT_NEAR(f.state.geometry.trajectory_unicycle.center_x, fitted.center_x, 1e-3);
}

// With several episodes the Review tab shows either all of them or the
// selected one: its histogram and VO times, not the session's.
TEST(ReviewPanel, FiguresOfTheSelectedEpisode) {
  dataset::Session s = testing::MakeSession();
  PanelFixture f(std::move(s));
  ASSERT_NO_THROW(f.state.doc->Do(SplitEpisode(f.state.doc->session, 0, 510)));
  f.Render("Review");
  const auto& g = f.state.geometry;
  const int forward = motion::Action{motion::Linear::kForward, motion::Angular::kStraight}.Index();
  const float all_stop = g.histogram_bar_x1[testing::kStop.Index()];
  const float all_forward = g.histogram_bar_x1[forward];
  ASSERT_GT(all_forward, g.histogram_bar_x0 + 1) << "walking in the first episode";
  f.state.SetFrame(550);  // the Episodes tab follows the playhead into the second episode
  f.state.SelectEpisode(1);  // frames 510-600: standing still (from 480)
  f.state.view.review_stats_scope = 1;
  f.Render("Review");
  EXPECT_GT(g.histogram_bar_x1[testing::kStop.Index()], all_stop) << "all of its frames: the longest bar";
  EXPECT_EQ(g.histogram_bar_x1[forward], g.histogram_bar_x0) << "no walking in it: no bar";
}

TEST(ReviewPanel, HistogramBarsAndQueueRowsMatchTheSession) {
  dataset::Session s = testing::MakeSession();
  for (int k = 100; k < 112; ++k) s.frames[k].vo.status = vo::FrameStatus::kFailed;
  s.corrections.push_back({{20, 60}, testing::kForwardLeft});
  PanelFixture f(std::move(s));
  cv::Mat img = f.Render("Review");
  const auto& st = f.state.derived.stats;
  const auto& g = f.state.geometry;
  int64_t top = 0;
  for (auto n : st.action_frames) top = std::max(top, n);
  int bars = 0;
  for (int i = 0; i < motion::kNumActions; ++i) {
    const float len = g.histogram_bar_x1[i] - g.histogram_bar_x0;
    if (st.action_frames[i] == 0) {
      EXPECT_EQ(len, 0) << i;
      continue;
    }
    ++bars;
    const float full = g.histogram_bar_x1[std::max_element(st.action_frames.begin(), st.action_frames.end()) -
                                          st.action_frames.begin()] - g.histogram_bar_x0;
    EXPECT_NEAR(len / full, static_cast<double>(st.action_frames[i]) / top, 0.02) << i;
    EXPECT_TRUE(testing::HasColour(img, static_cast<int>(g.histogram_bar_x1[i] - 1), static_cast<int>(g.histogram_bar_y[i]),
                                   ActionColor(i)))
        << motion::ToString(motion::Action::FromIndex(i));
  }
  EXPECT_GE(bars, 3);
  // One queue row per review item; clicking a row jumps there and selects its span.
  const auto& q = f.state.derived.review;
  ASSERT_GE(q.size(), 2u);
  ASSERT_EQ(g.review_rows.size(), q.size());
  bool has_failure = false;
  for (const auto& item : q) has_failure |= item.kind == ReviewKind::kVoFailure && item.range.Contains(105);
  EXPECT_TRUE(has_failure);
  const size_t pick = 1;
  f.Render("Review", 4, testing::ClickAt(200, g.review_rows[pick]));
  EXPECT_EQ(f.state.view.frame, q[pick].range.begin);
  ASSERT_TRUE(f.state.view.selection.has_value());
  EXPECT_EQ(f.state.view.selection->begin, q[pick].range.begin);
  EXPECT_EQ(f.state.ReviewIndex(), pick);
}

// In a narrow panel the queue's lines wrap (they had been cut off), and a
// click on a wrapped row's second line still chooses that row.
TEST(ReviewPanel, QueueLinesWrapInANarrowPanel) {
  dataset::Session s = testing::MakeSession();
  s.episodes[0].instruction.clear();
  s.episodes[0].range = {0, 300};
  dataset::Episode second = s.episodes[0];
  second.id = "ep001";
  second.range = {300, 600};
  s.episodes.push_back(second);
  PanelFixture f(std::move(s), 300, 600);
  f.Render("Review");
  const auto& q = f.state.derived.review;
  const auto& rows = f.state.geometry.review_rows;
  ASSERT_EQ(q.size(), 2u) << "the two episodes without an instruction";
  ASSERT_EQ(rows.size(), 2u);
  const float line = ImGui::GetTextLineHeightWithSpacing();
  EXPECT_GT(rows[1] - rows[0], 1.5f * line) << "the first item takes more than one line";
  f.Render("Review", 4, testing::ClickAt(150, rows[0] + line));
  EXPECT_EQ(f.state.ReviewIndex(), 0u);
  EXPECT_EQ(f.state.view.frame, 0);
}

// The session's warnings (VO failures, a head-worn look labelled with a
// phone's preset) head the Review tab, in the warning colour.
TEST(ReviewPanel, ShowsTheSessionsWarnings) {
  auto warning_pixels = [](const cv::Mat& img) {
    int n = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) n += testing::HasColour(img, x, y, IM_COL32(255, 179, 51, 255), 12);
    return n;
  };
  dataset::Session quiet = testing::MakeSession();
  quiet.warnings.clear();
  dataset::Session warned = quiet;
  warned.warnings = {"motion: the camera looks a median 22 deg off its direction of travel while walking",
                     "VO failed on 12 of 600 frames"};
  PanelFixture without(quiet), with(warned);
  EXPECT_EQ(warning_pixels(without.Render("Review")), 0);
  EXPECT_GT(warning_pixels(with.Render("Review")), 200);
}

TEST(HistoryPanel, ListsEditsAndClickingAnEntryGoesBackToIt) {
  PanelFixture f(testing::MakeSession());
  f.state.PaintFrames({10, 20}, testing::kStop.Index());
  f.state.PaintFrames({30, 40}, testing::kBackRight.Index());
  f.state.Do(SetInstruction(f.state.doc->session, 0, "Go to the kitchen."));
  f.Render("History");
  const auto rows = f.state.geometry.history_rows;
  ASSERT_EQ(rows.size(), 4u);  // (opened) + 3 edits
  f.Render("History", 4, testing::ClickAt(100, rows[1]));
  EXPECT_EQ(f.state.doc->undo.applied(), 1u);
  EXPECT_EQ(f.state.doc->session.corrections.size(), 1u);
  EXPECT_EQ(f.state.derived.labels[15], testing::kStop);  // derived data follows the jump
  f.Render("History", 4, testing::ClickAt(100, rows[0]));
  EXPECT_EQ(f.state.doc->undo.applied(), 0u);
  EXPECT_TRUE(f.state.doc->session.corrections.empty());
  f.Render("History", 4, testing::ClickAt(100, rows[3]));
  EXPECT_EQ(f.state.doc->undo.applied(), 3u);
  EXPECT_EQ(f.state.doc->session.episodes[0].instruction, "Go to the kitchen.");
}

// "split at cursor" is greyed out where it cannot split: a click there makes
// no edit and no error (the studio had shown "cannot split at frame ...").
TEST(EpisodesPanel, SplitAtCursorOnlyWhereBothPartsKeepAFrame) {
  PanelFixture f(testing::MakeSession());
  const int64_t first = f.state.doc->session.episodes[0].range.begin;
  f.state.SetFrame(first);
  f.Render("Episodes");
  const float x = f.state.geometry.split_button_x, y = f.state.geometry.split_button_y;
  ASSERT_GT(x, 0);
  f.Render("Episodes", 4, testing::ClickAt(x, y));
  EXPECT_EQ(f.state.doc->undo.size(), 0u);
  EXPECT_TRUE(f.state.error_message.empty()) << f.state.error_message;
  f.state.SetFrame(first + 100);
  f.Render("Episodes", 4, testing::ClickAt(x, y));
  ASSERT_EQ(f.state.doc->session.episodes.size(), 2u);
  EXPECT_EQ(f.state.doc->session.episodes[1].range.begin, first + 100);
  // The tab goes on with the part under the playhead: it had stayed on the
  // first part, said the frame was in no episode, and an instruction typed
  // next went to the part before the playhead.
  f.Render("Episodes");
  EXPECT_EQ(f.state.view.episode, 1u);
  EXPECT_FALSE(f.state.geometry.episode_not_at_playhead);
  // So after an edge moved past the playhead (the split undone and redone
  // elsewhere), and an edit of the selected episode's text keeps it.
  f.state.Undo();
  f.Render("Episodes");
  EXPECT_EQ(f.state.view.episode, 0u);
  f.state.Do([&] { return SplitEpisode(f.state.doc->session, 0, first + 150); });
  f.Render("Episodes");
  EXPECT_EQ(f.state.view.episode, 0u) << "frame " << first + 100 << " is still in the first part";
  f.state.Do([&] { return SplitEpisode(f.state.doc->session, 0, first + 50); });
  f.Render("Episodes");
  EXPECT_EQ(f.state.view.episode, 1u);
  f.state.SelectEpisode(2);
  f.state.Do(SetInstruction(f.state.doc->session, 2, "Chosen in the list."));
  f.Render("Episodes");
  EXPECT_EQ(f.state.view.episode, 2u) << "a text edit does not move the selection";
}

// Of two overlapping episodes, a split of the one chosen goes on with its
// part under the playhead, not with the other episode there.
TEST(EpisodesPanel, ASplitOfOneOfTwoOverlappingEpisodesKeepsToIt) {
  dataset::Session session = testing::MakeSession();
  session.episodes[0].range = {0, 200};
  dataset::Episode other = session.episodes[0];
  other.id = "ep001";
  other.range = {100, 300};
  session.episodes.push_back(other);
  PanelFixture f(session);
  f.state.SetFrame(150);
  f.state.SelectEpisode(1);
  f.Render("Episodes");
  ASSERT_EQ(f.state.view.episode, 1u);
  f.state.Do([&] { return SplitEpisode(f.state.doc->session, 1, 150); });
  f.Render("Episodes");
  const auto& episodes = f.state.doc->session.episodes;
  ASSERT_EQ(episodes.size(), 3u);
  ASSERT_LT(f.state.view.episode, episodes.size());
  EXPECT_EQ(episodes[f.state.view.episode].range, (dataset::FrameRange{150, 300})) << "not ep000, which holds 150 too";
}

// With its last episode removed a session exports nothing; the tab offers
// the way back (it had been blank, with only undo to get out).
TEST(EpisodesPanel, WithoutEpisodesOffersNewOnes) {
  PanelFixture f(testing::MakeSession());
  f.state.Do([&] { return RemoveEpisode(f.state.doc->session, 0); });
  ASSERT_TRUE(f.state.doc->session.episodes.empty());
  f.Render("Episodes");
  const auto& buttons = f.state.geometry.panel_buttons;
  ASSERT_EQ(buttons.count("whole video"), 1u);
  ASSERT_EQ(buttons.count("new from selection"), 1u);
  const auto [sx, sy] = buttons.at("new from selection");
  f.Render("Episodes", 4, testing::ClickAt(sx, sy));
  EXPECT_TRUE(f.state.doc->session.episodes.empty()) << "greyed out without a selection";
  f.state.view.selection = dataset::FrameRange{100, 200};
  f.Render("Episodes", 4, testing::ClickAt(sx, sy));
  ASSERT_EQ(f.state.doc->session.episodes.size(), 1u);
  EXPECT_EQ(f.state.doc->session.episodes[0].range, (dataset::FrameRange{100, 200}));
  f.state.Undo();
  f.Render("Episodes");
  const auto [wx, wy] = f.state.geometry.panel_buttons.at("whole video");
  f.Render("Episodes", 4, testing::ClickAt(wx, wy));
  ASSERT_EQ(f.state.doc->session.episodes.size(), 1u);
  EXPECT_EQ(f.state.doc->session.episodes[0].range, (dataset::FrameRange{0, 600}));
}

// Prompts can be changed: 'x' removes one (undoably), a click on one selects
// its frames and takes its text, and a prompt added on a selection reaching
// past the episode keeps to the episode (it had been refused as outside it).
TEST(EpisodesPanel, PromptsAreRemovedReusedAndKeptInsideTheEpisode) {
  dataset::Session s = testing::MakeSession();
  s.episodes[0].range = {100, 400};
  s.episodes[0].prompts = {{{120, 200}, "walk to the shelf"}, {{300, 350}, "turn left"}};
  PanelFixture f(std::move(s), 700, 900);
  f.state.SetFrame(150);
  f.Render("Episodes");
  const auto& buttons = f.state.geometry.panel_buttons;
  ASSERT_EQ(buttons.count("remove prompt 0"), 1u);
  ASSERT_EQ(buttons.count("prompt 1"), 1u);
  const auto [rx, ry] = buttons.at("remove prompt 0");
  f.Render("Episodes", 4, testing::ClickAt(rx, ry));
  const auto& prompts = f.state.doc->session.episodes[0].prompts;
  ASSERT_EQ(prompts.size(), 1u);
  EXPECT_EQ(prompts[0].text, "turn left");
  f.state.Undo();
  ASSERT_EQ(f.state.doc->session.episodes[0].prompts.size(), 2u);
  f.Render("Episodes");
  const auto [px, py] = f.state.geometry.panel_buttons.at("prompt 1");
  f.Render("Episodes", 4, testing::ClickAt(px, py));
  EXPECT_EQ(f.state.view.selection, (dataset::FrameRange{300, 350}));
  EXPECT_EQ(f.state.view.frame, 300);
  f.state.view.selection = dataset::FrameRange{350, 500};  // past the episode's end, 400
  f.Render("Episodes");
  const auto [ax, ay] = f.state.geometry.panel_buttons.at("add prompt on selection");
  f.Render("Episodes", 4, testing::ClickAt(ax, ay));
  ASSERT_EQ(f.state.doc->session.episodes[0].prompts.size(), 3u);
  EXPECT_EQ(f.state.doc->session.episodes[0].prompts[2].range, (dataset::FrameRange{350, 400}));
  EXPECT_EQ(f.state.doc->session.episodes[0].prompts[2].text, "turn left") << "the text of the prompt clicked";
  // Clicked, its frames still selected, a prompt is changed, not added again.
  f.Render("Episodes");
  const auto [qx, qy] = f.state.geometry.panel_buttons.at("prompt 1");
  f.Render("Episodes", 4, testing::ClickAt(qx, qy));
  ASSERT_EQ(f.state.geometry.panel_buttons.count("change prompt"), 1u);
  const auto [bx, by] = f.state.geometry.panel_buttons.at("prompt box");
  f.Render("Episodes", 4, testing::ClickAt(bx, by));
  f.Render("Episodes", 2, [](int i, InputFrame& in) {
    if (i == 0) in.text = " now";
  });
  const auto [cx, cy] = f.state.geometry.panel_buttons.at("change prompt");
  f.Render("Episodes", 4, testing::ClickAt(cx, cy));
  ASSERT_EQ(f.state.doc->session.episodes[0].prompts.size(), 3u);
  EXPECT_EQ(f.state.doc->session.episodes[0].prompts[1].text, "turn left now");
  EXPECT_EQ(f.state.doc->session.episodes[0].prompts[1].range, (dataset::FrameRange{300, 350}));
}

// The tag and prompt boxes belong to one episode: a tag loaded for one is
// not ready to set on another (it had been, and on another session too).
TEST(EpisodesPanel, TagAndPromptBoxesStartEmptyForAnotherEpisode) {
  dataset::Session s = testing::MakeSession();
  s.episodes = dataset::SplitEpisode(s, s.episodes[0].id, 300);
  s.episodes[0].tags = {{"goal", "door"}};
  PanelFixture f(std::move(s), 700, 900);
  f.state.SetFrame(10);
  f.Render("Episodes");
  const auto [tx, ty] = f.state.geometry.panel_buttons.at("tag goal");
  f.Render("Episodes", 4, testing::ClickAt(tx, ty));  // goal = door in the boxes
  f.state.SelectEpisode(1);
  f.state.SetFrame(400);
  f.Render("Episodes", 2);
  const auto [bx, by] = f.state.geometry.panel_buttons.at("set tag");
  f.Render("Episodes", 4, testing::ClickAt(bx, by));
  EXPECT_TRUE(f.state.doc->session.episodes[1].tags.empty()) << "the other episode's tag was not set here";
}

// Many episodes scroll in a list of six rows: two dozen had pushed the
// instruction box and the buttons below the panel.
TEST(EpisodesPanel, ManyEpisodesScrollAndLeaveRoomForTheEditor) {
  dataset::Session s = testing::MakeSession();
  for (int64_t at = 575; at > 0; at -= 25) s.episodes = dataset::SplitEpisode(s, s.episodes[0].id, at);
  ASSERT_EQ(s.episodes.size(), 24u);
  PanelFixture f(std::move(s), 800, 600);
  f.state.SetFrame(0);
  f.Render("Episodes");
  const float box_y = f.state.geometry.instruction_box_y, split_y = f.state.geometry.split_button_y;
  ASSERT_GT(box_y, 0);
  EXPECT_LT(split_y, 600) << "the buttons are inside the panel";
  const float row_h = ImGui::GetTextLineHeightWithSpacing();
  EXPECT_LT(box_y - f.state.geometry.episode_rows.front(), 9 * row_h) << "six rows and the hint above the box";
  // An episode chosen elsewhere (the strip) is scrolled into view.
  const float list_top = f.state.geometry.episode_rows.front();
  EXPECT_GT(f.state.geometry.episode_rows[20], list_top + 6 * row_h) << "below the list at first";
  f.state.SelectEpisode(20);
  f.Render("Episodes", 3);
  const float row20 = f.state.geometry.episode_rows[20];
  EXPECT_GT(row20, list_top);
  EXPECT_LT(row20, list_top + 6 * row_h);
}

// Text typed for one episode and left by clicking another in the list goes
// into the episode it was typed for, never into the one chosen.
TEST(EpisodesPanel, TypedInstructionIsKeptWhenAnotherEpisodeIsChosen) {
  dataset::Session s = testing::MakeSession();
  s.episodes = dataset::SplitEpisode(s, s.episodes[0].id, 300);
  PanelFixture f(std::move(s));
  f.state.SetFrame(f.state.doc->session.episodes[0].range.begin);
  f.Render("Episodes");
  const std::vector<float> rows = f.state.geometry.episode_rows;
  ASSERT_EQ(rows.size(), 2u);
  const float bx = f.state.geometry.instruction_box_x, by = f.state.geometry.instruction_box_y;
  ASSERT_GT(bx, 0);
  f.Render("Episodes", 4, testing::ClickAt(bx, by));
  f.Render("Episodes", 3, [](int i, InputFrame& in) {
    if (i == 0) in.keys_down = {GLFW_KEY_END};
    if (i == 1) in.text = " Then the door.";
  });
  ASSERT_TRUE(f.state.commit_pending_edit) << "the box is being typed into";
  const std::string typed = f.state.doc->session.episodes[0].instruction + " Then the door.";
  f.Render("Episodes", 4, testing::ClickAt(100, rows[1]));
  EXPECT_EQ(f.state.view.episode, 1u);
  EXPECT_EQ(f.state.doc->session.episodes[0].instruction, typed);
  EXPECT_NE(f.state.doc->session.episodes[1].instruction, typed);
  EXPECT_FALSE(f.state.commit_pending_edit);
}

// Between episodes the tab keeps the episode chosen last, and says the
// frame on screen is in none (an edit there had looked like one of the frame).
TEST(EpisodesPanel, SaysWhenThePlayheadIsInNoEpisode) {
  PanelFixture f(testing::MakeSession());
  f.state.Do(TrimEpisode(f.state.doc->session, 0, {10, 500}));
  f.state.SetFrame(20);
  f.Render("Episodes");
  EXPECT_FALSE(f.state.geometry.episode_not_at_playhead);
  f.state.SetFrame(5);
  f.Render("Episodes");
  EXPECT_TRUE(f.state.geometry.episode_not_at_playhead);
  EXPECT_EQ(f.state.view.episode, 0u) << "the episode chosen last stays";
}

// Ctrl+Q while typing an instruction asks about the typed text, as the
// window's close button does (it had done nothing while the box had focus).
TEST(EpisodesPanel, CtrlQWhileTypingAsksAboutTheTypedText) {
  PanelFixture f(testing::MakeSession(), 1280, 800);
  f.state.view.side_tab = "Episodes";
  OffscreenStudio& studio = *f.studio;  // the whole studio: its shortcuts
  studio.Render(3);
  const float bx = f.state.geometry.instruction_box_x, by = f.state.geometry.instruction_box_y;
  ASSERT_GT(bx, 0);
  studio.Render(4, testing::ClickAt(bx, by));
  studio.Render(3, [](int i, InputFrame& in) {
    if (i == 0) in.keys_down = {GLFW_KEY_END};
    if (i == 1) in.text = " Then the door.";
  });
  ASSERT_TRUE(f.state.commit_pending_edit) << "the box is being typed into";
  studio.Render(2, [](int i, InputFrame& in) {
    if (i == 0) in.keys_down = {GLFW_KEY_Q}, in.ctrl = true;
  });
  EXPECT_TRUE(f.state.confirm_close) << "the typed text is an unsaved change";
  EXPECT_FALSE(f.state.quit);
  EXPECT_NE(f.state.doc->session.episodes[0].instruction.find("Then the door."), std::string::npos);
}

// A long instruction wraps at the box's width (ImGui's box has no word
// wrap: it had run off the panel), the box grows to show it, and what is
// saved is the text as typed, one paragraph: no line break the wrap made.
TEST(EpisodesPanel, ALongInstructionWrapsInTheBoxAndIsSavedAsTyped) {
  dataset::Session s = testing::MakeSession();
  s.episodes[0].instruction = "Go to the\ndoor.";  // made elsewhere, with a line break
  PanelFixture f(std::move(s));
  f.Render("Episodes");
  const float bx = f.state.geometry.instruction_box_x, by = f.state.geometry.instruction_box_y;
  ASSERT_GT(bx, 0);
  // Clicked into and left without typing: the instruction stays as it was.
  f.Render("Episodes", 4, testing::ClickAt(bx, by));
  f.Render("Episodes", 4, testing::ClickAt(bx, 590));
  EXPECT_EQ(f.state.doc->session.episodes[0].instruction, "Go to the\ndoor.");
  EXPECT_FALSE(f.state.doc->dirty());
  const std::string sentence =
      " Walk down the corridor past the kitchen and the two chairs, turn left at the blue sofa, go on slowly along "
      "the bookshelf, and stop in front of the tall window where the red apple lies on the table, then wait there "
      "until the person next to the door has put the green apple and the orange down on the small round table.";
  f.Render("Episodes", 4, testing::ClickAt(bx, by));
  f.Render("Episodes", 3, [&](int i, InputFrame& in) {
    if (i == 0) in.ctrl = true, in.keys_down = {GLFW_KEY_END};
    if (i == 1) in.text = sentence;
  });
  // Three lines or more where two had been all it showed.
  EXPECT_GE(f.state.geometry.instruction_box_y, by + ImGui::GetTextLineHeight() / 2)
      << "the box grew for the wrapped lines";
  f.Render("Episodes", 3, [](int i, InputFrame& in) {
    if (i == 0) in.keys_down = {GLFW_KEY_ENTER};  // ends the edit: a prompt is one paragraph
  });
  EXPECT_EQ(f.state.doc->session.episodes[0].instruction, "Go to the door." + sentence);
  // Reopened (another revision), it wraps again from the saved text.
  f.state.Undo();
  f.state.Redo();
  f.Render("Episodes");
  EXPECT_EQ(f.state.doc->session.episodes[0].instruction, "Go to the door." + sentence);
}

// Typing a value passes through ones the options refuse ("0.02" starts with
// "0"): those are named in the panel, not applied and not an error modal,
// whose focus had left the slider's undo group open, swallowing every later
// edit and leaving Undo dead.
TEST(ParametersPanel, TypedValueIsAppliedWhenValidAndItsUndoGroupEnds) {
  PanelFixture f(testing::MakeSession(), 800, 900);
  const double q_before = f.state.doc->session.motion.kalman_q;
  ASSERT_NE(q_before, 0.02);
  f.Render("Parameters");
  const auto [qx, qy] = f.state.geometry.panel_buttons.at("parameter kalman q");
  f.Render("Parameters", 4, [&](int i, InputFrame& in) {  // Ctrl+click: type a value
    in.mouse_x = qx;
    in.mouse_y = qy;
    in.ctrl = i <= 2;
    in.mouse_down[0] = i == 1;
  });
  f.Render("Parameters", 2, [](int i, InputFrame& in) {
    if (i == 0) in.text = "0";
  });
  EXPECT_EQ(f.state.doc->session.motion.kalman_q, q_before) << "0 is refused, not applied";
  EXPECT_TRUE(f.state.error_message.empty()) << f.state.error_message;
  f.Render("Parameters", 2, [](int i, InputFrame& in) {
    if (i == 0) in.text = ".02";
  });
  EXPECT_DOUBLE_EQ(f.state.doc->session.motion.kalman_q, 0.02);
  f.Render("Parameters", 3, [](int i, InputFrame& in) {
    if (i == 0) in.keys_down = {GLFW_KEY_ENTER};
  });
  EXPECT_FALSE(f.state.doc->undo.InGroup()) << "the typed value's group ended with the typing";
  f.state.PaintFrames({100, 120}, motion::Action{motion::Linear::kForward, motion::Angular::kLeft}.Index());
  ASSERT_EQ(f.state.doc->undo.History().size(), 2u);
  EXPECT_EQ(f.state.doc->undo.History()[0].rfind("change kalman q", 0), 0u) << f.state.doc->undo.History()[0];
  f.state.Undo();
  EXPECT_TRUE(f.state.doc->session.corrections.empty());
  EXPECT_DOUBLE_EQ(f.state.doc->session.motion.kalman_q, 0.02);
  EXPECT_EQ(f.state.doc->session.motion.name, "default (edited)") << "no longer the preset it came from";
  f.state.Undo();
  EXPECT_EQ(f.state.doc->session.motion.kalman_q, q_before);
}

// A drag whose tab goes to the back (N during the drag brings another tab)
// ends its undo group: it had stayed open, every later edit inside it and
// Undo dead until the Parameters tab came back.
TEST(ParametersPanel, ADragEndsItsUndoGroupWhenTheTabIsNoLongerDrawn) {
  PanelFixture f(testing::MakeSession(), 800, 900);
  f.Render("Parameters");
  const auto [tx, ty] = f.state.geometry.panel_buttons.at("parameter turn threshold");
  f.Render("Parameters", 4, [&](int i, InputFrame& in) {  // press and drag to the right
    in.mouse_x = tx + 40.0f * i;
    in.mouse_y = ty;
    in.mouse_down[0] = true;
  });
  ASSERT_TRUE(f.state.doc->undo.InGroup());
  f.Render("Episodes", 3, [&](int, InputFrame& in) {  // the button still held
    in.mouse_x = tx + 160;
    in.mouse_y = ty;
    in.mouse_down[0] = true;
  });
  EXPECT_FALSE(f.state.doc->undo.InGroup());
  f.state.PaintFrames({100, 120}, motion::Action{motion::Linear::kForward, motion::Angular::kLeft}.Index());
  EXPECT_EQ(f.state.doc->undo.History().size(), 2u) << "the paint is an edit of its own";
  f.state.Undo();
  EXPECT_TRUE(f.state.doc->session.corrections.empty()) << "Undo works";
}

// Save preset replaces a file only when asked, and names the preset after
// its file (it had overwritten in silence and kept the name "default").
TEST(ParametersPanel, SavePresetAsksBeforeReplacingAndNamesThePresetAfterItsFile) {
  egonav::testing::TempDir dir;
  PanelFixture f(testing::MakeSession(), 800, 900);
  const fs::path file = dir / "mine.json";
  WriteFileAtomic(file, "{\"precious\": true}");
  f.Render("Parameters");
  const auto [px, py] = f.state.geometry.panel_buttons.at("preset file");
  f.Render("Parameters", 4, testing::ClickAt(px, py));
  f.Render("Parameters", 26, [&](int i, InputFrame& in) {  // "preset.json" erased, the file's path typed
    if (i == 0) in.keys_down = {GLFW_KEY_END};
    if (i > 0 && i < 25 && i % 2 == 1) in.keys_down = {GLFW_KEY_BACKSPACE};
    if (i == 25) in.text = file.string();
  });
  const auto [sx, sy] = f.state.geometry.panel_buttons.at("save preset");
  f.Render("Parameters", 4, testing::ClickAt(sx, sy));
  EXPECT_EQ(ReadFileBytes(file, "preset"), "{\"precious\": true}") << "not replaced before the answer";
  ASSERT_EQ(f.state.geometry.panel_buttons.count("replace preset"), 1u);
  const auto [rx, ry] = f.state.geometry.panel_buttons.at("replace preset");
  f.Render("Parameters", 4, testing::ClickAt(rx, ry));
  ASSERT_NE(ReadFileBytes(file, "preset"), "{\"precious\": true}") << f.state.log.back();
  const motion::MotionOptions saved = motion::LoadMotionPreset(file.string());
  EXPECT_EQ(saved.name, "mine");
  EXPECT_EQ(saved.kalman_q, f.state.doc->session.motion.kalman_q);
}

// A review item about an episode selects it, also where it begins inside
// another episode that was selected (that one had stayed in the tab).
TEST(ReviewPanel, ItemAboutAnEpisodeSelectsIt) {
  dataset::Session s = testing::MakeSession();
  dataset::Episode inner = s.episodes[0];
  inner.id = "ep001";
  inner.range = {s.episodes[0].range.begin + 100, s.episodes[0].range.begin + 200};
  inner.instruction.clear();
  s.episodes.push_back(inner);
  PanelFixture f(std::move(s));
  f.state.SetFrame(f.state.doc->session.episodes[0].range.begin);
  f.Render("Review");
  ASSERT_EQ(f.state.view.episode, 0u);
  const auto& q = f.state.derived.review;
  const auto item = std::find_if(q.begin(), q.end(), [](const ReviewItem& r) { return r.kind == ReviewKind::kNoInstruction; });
  ASSERT_NE(item, q.end());
  const size_t index = static_cast<size_t>(item - q.begin());
  ASSERT_LT(index, f.state.geometry.review_rows.size());
  f.Render("Review", 4, testing::ClickAt(100, f.state.geometry.review_rows[index]));
  EXPECT_EQ(f.state.view.frame, inner.range.begin);
  EXPECT_EQ(f.state.view.episode, 1u);
}

// The strip's tooltips say in words what each lane shows under the mouse,
// the VO lane's colour key included; frames trimmed off are said to be.
// A threshold past its clip limit can never fire and is off the plot: the
// legend says so (the paper preset's backward -1.50 had read like any other).
TEST(TimelinePanel, ThresholdsPastTheClipLimitSaySo) {
  PanelFixture f(testing::MakeSession(), 1280, 800);
  f.Render("Timeline");
  ASSERT_FALSE(f.state.geometry.threshold_legend.empty());
  for (const std::string& entry : f.state.geometry.threshold_legend)
    EXPECT_EQ(entry.find("never"), std::string::npos) << entry;
  motion::MotionOptions o = f.state.doc->session.motion;
  o.backward_threshold = -1.5;
  f.state.Do(std::make_unique<SetMotionOptionsCommand>(o, "backward threshold"));
  f.Render("Timeline");
  EXPECT_EQ(f.state.geometry.threshold_legend[1], "backward -1.50 (past the clip limit: never)");
  EXPECT_EQ(f.state.geometry.threshold_legend[0].find("never"), std::string::npos);
}

TEST(TimelineLanes, DescribeWhatIsUnderTheMouse) {
  dataset::Session s = testing::MakeSession();
  s.episodes[0].range = {100, 400};
  s.episodes[0].prompts.push_back({{120, 200}, "walk to the bookshelf"});
  s.episodes[0].prompts.push_back({{180, 220}, "turn at the shelf"});
  PanelFixture f(std::move(s));
  f.state.Refresh();
  const auto lanes = MakeDefaultLanes();
  ASSERT_EQ(lanes.size(), 6u);
  std::vector<std::string> names;
  for (const auto& lane : lanes) names.push_back(lane->Name());
  EXPECT_EQ(names, (std::vector<std::string>{"final", "manual", "automatic", "VO", "episodes", "prompts"}));
  const int64_t first = f.state.first_frame();
  EXPECT_NE(lanes[3]->Describe(f.state, 10).find("(dim green ok, amber low_parallax, teal pure_rotation, brown stationary, white failed)"), std::string::npos);
  EXPECT_EQ(lanes[4]->Describe(f.state, 50 - first), "not in any episode (not exported)");
  EXPECT_NE(lanes[4]->Describe(f.state, 150 - first).find("episode ep000 (frames 100-399)"), std::string::npos);
  EXPECT_EQ(lanes[5]->Describe(f.state, 150 - first), "prompt (ep000): \"walk to the bookshelf\"");
  EXPECT_TRUE(lanes[5]->Describe(f.state, 250 - first).empty());
  // Where prompts overlap, the one exported (the last), and that there are others.
  EXPECT_EQ(dataset::PromptAt(f.state.doc->session.episodes[0], 190), "turn at the shelf");
  EXPECT_EQ(lanes[5]->Describe(f.state, 190 - first),
            "prompt (ep000): \"turn at the shelf\"\nover 1 earlier prompt here: the last added is the one exported");
  EXPECT_EQ(lanes[0]->Describe(f.state, 150 - first).rfind("final: ", 0), 0u);
  EXPECT_FALSE(lanes[4]->dims_outside_episodes());
  EXPECT_TRUE(lanes[0]->dims_outside_episodes());
}

}  // namespace
}  // namespace egonav::ui
