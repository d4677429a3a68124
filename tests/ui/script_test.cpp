// --script commands end to end: edits, undo, save, screenshot content.
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "tests/test_support.h"
#include "tests/ui/session_fixture.h"
#include "tests/ui/video_fixture.h"
#include "ui/app/app_state.h"
#include "ui/app/offscreen_app.h"
#include "ui/app/script.h"
#include "ui/commands/session_commands.h"
#include "ui/gfx/palette.h"
#include "core/video/frame_source.h"

namespace egonav::ui {
namespace {

TEST(Script, EditsUndoSaveAndScreenshot) {
  egonav::testing::TempDir dir;
  dataset::SaveSession(testing::MakeSession(), dir / "s.json");
  std::ofstream(dir / "edit.txt") << "# scripted edits\n"
                                  << "open " << (dir / "s.json").string() << "\n"
                                  << "paint 100 200 stop_straight\n"
                                  << "paint 300 320 backward_right\n"
                                  << "undo\n"
                                  << "instruction Find the red apple.\n"
                                  << "set turn_threshold 1.4\n"
                                  << "frame 150\n"
                                  << "save\n"
                                  << "screenshot " << (dir / "shot.png").string() << "\n";
  AppState state;
  state.wait_for_frames = true;
  OffscreenStudio studio(state, 1200, 760);
  RunScript(state, dir / "edit.txt", {[&](const std::filesystem::path& p) { studio.Screenshot(p); }});
  dataset::Session saved = dataset::LoadSession(dir / "s.json");
  ASSERT_EQ(saved.corrections.size(), 1u);
  EXPECT_EQ(saved.FinalAction(150), testing::kStop);
  EXPECT_EQ(saved.FinalAction(310), saved.frames[310].signals.action);
  EXPECT_EQ(saved.episodes[0].instruction, "Find the red apple.");
  EXPECT_DOUBLE_EQ(saved.motion.turn_threshold, 1.4);
  EXPECT_EQ(saved.FinalAction(260), testing::kForward);  // recomputed: no turn now
  cv::Mat shot = cv::imread((dir / "shot.png").string());
  ASSERT_EQ(shot.cols, 1200);
  // The strip shows the stop_straight correction colour somewhere in the bottom half.
  uint8_t r, g, b;
  ColorToRgb(ActionColor(testing::kStop.Index()), r, g, b);
  int stop_pixels = 0;
  for (int y = shot.rows / 2; y < shot.rows; ++y)
    for (int x = 0; x < shot.cols; ++x) {
      const auto p = shot.at<cv::Vec3b>(y, x);
      stop_pixels += std::abs(p[2] - r) < 4 && std::abs(p[1] - g) < 4 && std::abs(p[0] - b) < 4;
    }
  EXPECT_GT(stop_pixels, 100);
}

TEST(Script, PresetsByNameAndAnyNumericFieldUndoable) {
  egonav::testing::TempDir dir;
  dataset::SaveSession(testing::MakeSession(), dir / "s.json");
  std::ofstream(dir / "tune.txt") << "open " << (dir / "s.json").string() << "\n"
                                  << "preset head-worn\n"
                                  << "set cosine_gaze_tolerance_deg 45\n"
                                  << "set min_run_frames 20\n"
                                  << "set median_window_frames 7\n"
                                  << "undo\n"
                                  << "save\n";
  AppState state;
  RunScript(state, dir / "tune.txt", {});
  dataset::Session saved = dataset::LoadSession(dir / "s.json");
  EXPECT_EQ(saved.motion.name, "head-worn");
  EXPECT_DOUBLE_EQ(saved.motion.cosine_gaze_tolerance_deg, 45);
  EXPECT_EQ(saved.motion.min_run_frames, 20);
  EXPECT_EQ(saved.motion.median_window_frames, 5);  // undone
  // A field that is not numeric, or a value the preset rejects, names the line.
  for (const std::string bad : {"set smoother 1", "set speed_gate 1", "set cosine_gaze_tolerance_deg 95",
                                "set min_run_frames 7.5", "set min_run_frames 5e9", "preset no-such-preset"}) {
    std::ofstream(dir / "bad.txt") << "open " << (dir / "s.json").string() << "\n" << bad << "\n";
    AppState fresh;
    try {
      RunScript(fresh, dir / "bad.txt", {});
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("bad.txt:2"), std::string::npos) << e.what();
    }
  }
}

// In a 1280x720 window the video gives way to the timeline: the action
// legend (its last swatch, backward_right) is drawn above the status bar. In
// an 800 px wide one it takes short names rather than run off the window.
TEST(Script, AtALaptopsWindowSizeTheStripsLegendShows) {
  egonav::testing::TempDir dir;
  dataset::SaveSession(testing::MakeSession(), dir / "s.json");
  for (const cv::Size size : {cv::Size(1280, 720), cv::Size(800, 640)}) {
    AppState state;
    state.wait_for_frames = true;
    OffscreenStudio studio(state, size.width, size.height);
    RunScriptLine(state, "open " + (dir / "s.json").string(), {});
    studio.Screenshot(dir / "small.png");
    const cv::Mat shot = cv::imread((dir / "small.png").string());
    ASSERT_EQ(shot.size(), size);
    uint8_t r, g, b;
    ColorToRgb(ActionColor(motion::Action{motion::Linear::kBackward, motion::Angular::kRight}.Index()), r, g, b);
    int swatch = 0;
    for (int y = shot.rows - 60; y < shot.rows - 20; ++y)
      for (int x = 0; x < shot.cols; ++x) {
        const auto p = shot.at<cv::Vec3b>(y, x);
        swatch += std::abs(p[2] - r) < 4 && std::abs(p[1] - g) < 4 && std::abs(p[0] - b) < 4;
      }
    EXPECT_GE(swatch, 30) << "the legend's backward_right swatch (8x8 px) above the status bar, at " << size;
  }
}

// A script edits the episode its frames are in: 'frame 120' then
// 'instruction ...' had set the first episode's instruction over its own.
TEST(Script, InstructionAndTrimEditTheEpisodeThatHoldsTheirFrames) {
  egonav::testing::TempDir dir;
  dataset::SaveSession(testing::MakeSession(), dir / "s.json");
  AppState state;
  RunScriptLine(state, "open " + (dir / "s.json").string(), {});
  RunScriptLine(state, "split 90", {});
  RunScriptLine(state, "frame 10", {});
  RunScriptLine(state, "instruction First half goal.", {});
  RunScriptLine(state, "frame 120", {});
  RunScriptLine(state, "instruction Second half goal.", {});
  const auto& episodes = state.doc->session.episodes;
  ASSERT_EQ(episodes.size(), 2u);
  EXPECT_EQ(episodes[0].instruction, "First half goal.");
  EXPECT_EQ(episodes[1].instruction, "Second half goal.");
  RunScriptLine(state, "trim 100 170", {});
  EXPECT_EQ(episodes[1].range, (dataset::FrameRange{100, 170}));
  EXPECT_EQ(episodes[0].range.end, 90) << "the first episode is left as it was";
  // A trim keeps part of an episode; one reaching over the next is refused.
  auto message = [&](const std::string& line) { return egonav::testing::ErrorOf([&] { RunScriptLine(state, line, {}); }); };
  EXPECT_NE(message("trim 10 150").find("a trim keeps part of the episode"), std::string::npos);
  EXPECT_NE(message("instruction").find("expected 'instruction TEXT'"), std::string::npos)
      << "an empty instruction had cleared it";
  EXPECT_EQ(episodes[1].instruction, "Second half goal.");
  // A frame between the episodes (90-99, trimmed off) is in none: 'instruction'
  // and 'tag' had edited the selected episode there.
  RunScriptLine(state, "frame 95", {});
  EXPECT_NE(message("instruction Gap goal.").find("frame 95 is in no episode (ep000 0-89, ep001 100-169)"),
            std::string::npos)
      << message("instruction Gap goal.");
  EXPECT_NE(message("tag fruit kiwi").find("frame 95 is in no episode"), std::string::npos);
  EXPECT_EQ(episodes[1].instruction, "Second half goal.");
  EXPECT_EQ(episodes[1].tags.count("fruit"), 0u);
  // 'prompt' adds a prompt for some frames to the episode holding them; it
  // had been another name for 'instruction' and replaced it.
  RunScriptLine(state, "prompt 120 150 Turn left at the shelf. # not a comment", {});
  EXPECT_EQ(episodes[1].instruction, "Second half goal.");
  ASSERT_EQ(episodes[1].prompts.size(), 1u);
  EXPECT_EQ(episodes[1].prompts[0].range, (dataset::FrameRange{120, 150}));
  EXPECT_EQ(episodes[1].prompts[0].text, "Turn left at the shelf. # not a comment");
  EXPECT_TRUE(episodes[0].prompts.empty());
  EXPECT_NE(message("prompt 150 120 x").find("expected 'prompt FIRST END TEXT, END past FIRST'"), std::string::npos);
  EXPECT_NE(message("prompt 120 150").find("expected 'prompt FIRST END TEXT"), std::string::npos);
  // A session without episodes (all removed in the Episodes tab): an error, not a crash.
  state.doc->session.episodes.clear();
  EXPECT_NE(message("prompt 120 150 x").find("the session has no episode"), std::string::npos);
  EXPECT_NE(message("instruction x").find("the session has no episode"), std::string::npos);
}

// A script's export replaces an earlier one only when the line says so, as
// `egonav export` does with --overwrite (it had replaced it in silence).
TEST(Script, ExportReplacesAnEarlierExportOnlyWhenTold) {
  egonav::testing::TempDir dir;
  testing::WriteTestVideo(dir / "walk.avi", 60);
  dataset::SaveSession(testing::MakeSession(testing::TestVideoSpec(dir / "walk.avi", 60)), dir / "s.json");
  AppState state;
  RunScriptLine(state, "open " + (dir / "s.json").string(), {});
  RunScriptLine(state, "instruction Go to the door.", {});
  const std::string out = (dir / "episodes").string();
  RunScriptLine(state, "export folder " + out, {});
  ASSERT_TRUE(std::filesystem::exists(dir / "episodes" / "folder" / "ep000" / "actions.csv"));
  RunScriptLine(state, "instruction Go to the window.", {});
  const std::string refused = egonav::testing::ErrorOf([&] { RunScriptLine(state, "export folder " + out, {}); });
  EXPECT_NE(refused.find("holds an earlier export"), std::string::npos) << refused;
  RunScriptLine(state, "export folder " + out + " overwrite", {});
  std::ifstream meta(dir / "episodes" / "folder" / "ep000" / "episode.json");
  const std::string text((std::istreambuf_iterator<char>(meta)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Go to the window."), std::string::npos);
  EXPECT_NE(egonav::testing::ErrorOf([&] { RunScriptLine(state, "export folder " + out + " now", {}); })
                .find("expected 'export aloha|hdf5|folder|tum|all DIR [overwrite]'"),
            std::string::npos);
}

// A session whose video moved: the script is told how to point to it, in its
// own terms, and 'video PATH' does what the studio's prompt does.
TEST(Script, AMovedVideoIsPointedToWithAVideoLine) {
  egonav::testing::TempDir dir;
  dataset::Session session = testing::MakeSession(testing::TestVideoSpec(dir / "gone.avi", 60));
  session.episodes[0].instruction = "Go to the door.";
  dataset::SaveSession(session, dir / "s.json");
  testing::WriteTestVideo(dir / "moved.avi", 60);
  AppState state;
  RunScriptLine(state, "open " + (dir / "s.json").string(), {});
  const std::string out = (dir / "episodes").string();
  EXPECT_NE(egonav::testing::ErrorOf([&] { RunScriptLine(state, "export folder " + out, {}); })
                .find("give its new location with a 'video PATH' line first"),
            std::string::npos);
  EXPECT_NE(egonav::testing::ErrorOf([&] { RunScriptLine(state, "video " + (dir / "nope.avi").string(), {}); })
                .find("no video file there"),
            std::string::npos);
  RunScriptLine(state, "video " + (dir / "moved.avi").string(), {});
  EXPECT_EQ(state.doc->session.source.path, (dir / "moved.avi").string());
  EXPECT_TRUE(state.doc->dirty()) << "an edit, saved with the session";
  EXPECT_EQ(state.log.back(), "video: " + (dir / "moved.avi").string()) << "the status bar had gone on with 'not found'";
  RunScriptLine(state, "export folder " + out, {});
  EXPECT_TRUE(std::filesystem::exists(dir / "episodes" / "folder" / "ep000" / "actions.csv"));
  EXPECT_FALSE(state.video_missing);
  RunScriptLine(state, "undo", {});  // the relocation: the video is missing again, and said to be
  EXPECT_EQ(state.doc->session.source.path, (dir / "gone.avi").string());
  EXPECT_FALSE(state.frames) << "the player had kept showing the moved file";
  EXPECT_EQ(state.log.back(), "video not found: " + (dir / "gone.avi").string());
  EXPECT_FALSE(state.video_missing) << "no one to ask in a script: the studio's dialog stays out of screenshots";
}

// A remuxed copy of the video (other bytes, the same frames) is taken only
// when the line says it is the same recording, and only when its frame count,
// size and rate agree; the session then knows the copy, and exports from it.
TEST(Script, ARemuxedVideoIsTakenAsTheSameRecordingWhenTold) {
  egonav::testing::TempDir dir;
  testing::SaveExportableVideoSession(dir.path());
  const std::string remuxed = (dir / "remuxed.mkv").string(), cut = (dir / "cut.avi").string();
  const std::string ffmpeg = "ffmpeg -loglevel error -y -i '" + (dir / "walk.avi").string() + "' -c copy ";
  ASSERT_EQ(std::system((ffmpeg + "'" + remuxed + "'").c_str()), 0);
  ASSERT_EQ(std::system((ffmpeg + "-frames:v 20 '" + cut + "'").c_str()), 0);
  AppState state;
  RunScriptLine(state, "open " + (dir / "s.json").string(), {});
  EXPECT_NE(egonav::testing::ErrorOf([&] { RunScriptLine(state, "video " + remuxed, {}); })
                .find("is not the video this session was made from"),
            std::string::npos);
  EXPECT_NE(egonav::testing::ErrorOf([&] { RunScriptLine(state, "video " + cut + " same-recording", {}); })
                .find("is not the recording processed as " + (dir / "walk.avi").string() +
                      ": frame count 60 (this file: 20)"),
            std::string::npos);
  EXPECT_EQ(state.doc->session.source.path, (dir / "walk.avi").string()) << "refused lines change nothing";
  RunScriptLine(state, "video " + remuxed + " same-recording", {});
  EXPECT_EQ(state.doc->session.source.path, remuxed);
  EXPECT_EQ(state.doc->session.source.fingerprint, video::FileFingerprint(remuxed));
  RunScriptLine(state, "export folder " + (dir / "episodes").string(), {});
  EXPECT_TRUE(std::filesystem::exists(dir / "episodes" / "folder" / "ep000" / "actions.csv"));
  RunScriptLine(state, "undo", {});
  EXPECT_EQ(state.doc->session.source.fingerprint, video::FileFingerprint(dir / "walk.avi"));
  // Another file put where the video was: the export's refusal is said in the
  // script's words, not egonav export's --same-recording.
  std::filesystem::copy_file(cut, dir / "walk.avi", std::filesystem::copy_options::overwrite_existing);
  const std::string refused =
      egonav::testing::ErrorOf([&] { RunScriptLine(state, "export folder " + (dir / "again").string(), {}); });
  EXPECT_NE(refused.find("say so with a 'video " + (dir / "walk.avi").string() + " same-recording' line first"),
            std::string::npos)
      << refused;
  EXPECT_EQ(refused.find("--same-recording"), std::string::npos) << refused;
}

// No one answers the studio's questions in a script: a session with unsaved
// edits is not replaced by processing, and an autosave holding edits nobody
// saved (a studio that crashed) is neither recovered nor dropped by a save.
TEST(Script, UnansweredQuestionsLoseNoEdits) {
  egonav::testing::TempDir dir;
  Document crashed = testing::SavedDocument(dir / "s.json");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  crashed.Do(std::make_unique<PaintActionCommand>(dataset::FrameRange{0, 50}, testing::kStop));
  WriteAutosave(crashed);
  std::vector<std::string> warnings;
  ScriptHooks hooks{.warning = [&](const std::string& w) { warnings.push_back(w); }};
  AppState state;
  RunScriptLine(state, "open " + crashed.path.string(), hooks);
  ASSERT_EQ(warnings.size(), 2u);  // the autosave; the fixture's video is nowhere
  EXPECT_NE(warnings[0].find("s.json.autosave holds edits that were never saved"), std::string::npos) << warnings[0];
  RunScriptLine(state, "paint 60 70 stop_left", hooks);
  const std::string refused = egonav::testing::ErrorOf([&] { RunScriptLine(state, "save", hooks); });
  EXPECT_NE(refused.find("saving would drop them"), std::string::npos) << refused;
  ASSERT_TRUE(FindRecovery(crashed.path));
  EXPECT_EQ(RecoverDocument(crashed.path).session.FinalAction(10), testing::kStop);
  EXPECT_NE(egonav::testing::ErrorOf([&] { RunScriptLine(state, "process walk.mp4 other.session.json", hooks); })
                .find("the open session has unsaved changes"),
            std::string::npos);
  EXPECT_EQ(state.doc->path, crashed.path);
  EXPECT_FALSE(state.job.running());
  // Saved elsewhere, the autosave is not this file's: kept, and the save goes ahead.
  RunScriptLine(state, "save " + (dir / "copy.json").string(), hooks);
  EXPECT_TRUE(FindRecovery(crashed.path));
}

// Words a script gets wrong are errors, not silent no-ops; a paint past the
// session's end keeps only the session's frames.
TEST(Script, UnknownWordsAreErrorsAndPaintsStayInsideTheSession) {
  egonav::testing::TempDir dir;
  dataset::SaveSession(testing::MakeSession(), dir / "s.json");
  AppState state;
  RunScriptLine(state, "open " + (dir / "s.json").string(), {});
  const int64_t end = state.first_frame() + state.frame_count();
  RunScriptLine(state, "paint " + std::to_string(end - 10) + " " + std::to_string(end + 100) + " stop_straight", {});
  ASSERT_EQ(state.doc->session.corrections.size(), 1u);
  EXPECT_EQ(state.doc->session.corrections[0].range, (dataset::FrameRange{end - 10, end}));
  auto message = [&](const std::string& line) {
    return egonav::testing::ErrorOf([&] { RunScriptLine(state, line, {}); });
  };
  EXPECT_NE(message("paint " + std::to_string(end + 5) + " " + std::to_string(end + 9) + " stop_straight")
                .find("no frame of the session"),
            std::string::npos);
  // clear and select keep to the session's frames too: outside it, clear had
  // made an undo step of nothing, and select a selection digits would paint.
  const size_t steps = state.doc->undo.size();
  EXPECT_NE(message("clear " + std::to_string(end + 5) + " " + std::to_string(end + 9)).find("no frame of the session"),
            std::string::npos);
  EXPECT_NE(message("clear -5 -1").find("no frame of the session"), std::string::npos);
  EXPECT_EQ(state.doc->undo.size(), steps);
  EXPECT_NE(message("select " + std::to_string(end + 5) + " " + std::to_string(end + 9)).find("no frame of the session"),
            std::string::npos);
  RunScriptLine(state, "select " + std::to_string(end - 5) + " " + std::to_string(end + 50), {});
  EXPECT_EQ(state.view.selection, (dataset::FrameRange{end - 5, end}));
  EXPECT_NE(message("tab Nonexistent").find("no side tab 'Nonexistent' (Trajectory, Parameters, Episodes, Review, "
                                            "History)"),
            std::string::npos);
  RunScriptLine(state, "tab history", {});
  EXPECT_EQ(state.view.side_tab, "History") << "tab names in any case";
  EXPECT_NE(message("Paint 10 20 stop_straight").find("unknown command (commands are lower case: 'paint')"),
            std::string::npos);
  // A wrong argument says how the command is written; one too many is named.
  EXPECT_NE(message("tool brush").find("expected 'tool paint|select|scrub'"), std::string::npos);
  EXPECT_NE(message("overlays yes").find("expected 'overlays on|off'"), std::string::npos);
  EXPECT_NE(message("paint 20 10 stop_straight").find("expected 'paint FIRST END ACTION, END past FIRST"),
            std::string::npos);
  EXPECT_NE(message("frame 12 13").find("unexpected '13' (expected 'frame N')"), std::string::npos);
  EXPECT_EQ(state.view.frame, state.first_frame()) << "a line with an error changes nothing";
  EXPECT_NE(message("set kalman_q fast").find("set kalman_q fast: takes a number"), std::string::npos);
  EXPECT_NE(message("set kalman_q").find("expected 'set FIELD VALUE'"), std::string::npos);
  // Fields that are not numbers are set too: booleans and enums, checked as in a preset file.
  EXPECT_NE(message("set estimate_mounting 0").find("set estimate_mounting 0: takes true or false"),
            std::string::npos);
  EXPECT_NE(message("set smoother kalmann").find("unknown value 'kalmann'"), std::string::npos);
  const motion::MotionOptions before = state.doc->session.motion;
  ASSERT_EQ(before.smoother, motion::Smoother::kRts);
  RunScriptLine(state, "set smoother kalman", {});
  EXPECT_EQ(state.doc->session.motion.smoother, motion::Smoother::kKalman);
  RunScriptLine(state, std::string("set estimate_mounting ") + (before.estimate_mounting ? "false" : "true"), {});
  EXPECT_NE(state.doc->session.motion.estimate_mounting, before.estimate_mounting);
  RunScriptLine(state, "undo", {});
  RunScriptLine(state, "undo", {});
  EXPECT_EQ(state.doc->session.motion.smoother, before.smoother);
  EXPECT_EQ(state.doc->session.motion.estimate_mounting, before.estimate_mounting);
  // A preset that cannot fire an action is said, as the Review tab says it.
  std::vector<std::string> warnings;
  RunScriptLine(state, "set forward_threshold 1.5", {.warning = [&](const std::string& w) { warnings.push_back(w); }});
  ASSERT_FALSE(warnings.empty());
  EXPECT_EQ(warnings[0].rfind("set forward_threshold 1.5: ", 0), 0u) << warnings[0];
  RunScriptLine(state, "undo", {});
  EXPECT_NE(message("frame 12.5").find("expected 'frame N'"), std::string::npos) << "not frame 12";
  EXPECT_NE(message("undo 3").find("unexpected '3' (expected 'undo')"), std::string::npos);
  RunScriptLine(state, "redo", {});
  EXPECT_NE(message("redo").find("nothing to redo"), std::string::npos) << "a script that lost count is told";
  RunScriptLine(state, "undo", {});
  // A comment after a command, and spaces after a name, are not part of it.
  RunScriptLine(state, "frame 12 # go to twelve", {});
  EXPECT_EQ(state.view.frame, 12);
  RunScriptLine(state, "tab Episodes  \r", {});
  EXPECT_EQ(state.view.side_tab, "Episodes");
  RunScriptLine(state, "instruction Find room #3.", {});
  EXPECT_EQ(state.doc->session.episodes[0].instruction, "Find room #3.");
  EXPECT_NE(message("frame " + std::to_string(end)).find("not a frame of the session"), std::string::npos)
      << "a frame past the end is not clamped in silence";
  // A second split further on splits the part that holds the frame.
  RunScriptLine(state, "split 60", {});
  RunScriptLine(state, "split 61", {});
  ASSERT_EQ(state.doc->session.episodes.size(), 3u);
  EXPECT_EQ(state.doc->session.episodes[1].range, (dataset::FrameRange{60, 61}));
  // With unsaved edits, another session is not opened over them.
  EXPECT_NE(message("open walk.mp4").find("open walk.mp4: opens a session JSON; a video is processed first: "
                                          "'process VIDEO SESSION.json'"),
            std::string::npos)
      << "it had said the video was not valid JSON";
  EXPECT_NE(message("open " + (dir / "s.json").string()).find("the open session has unsaved changes"),
            std::string::npos);
  RunScriptLine(state, "tab Review", {});
  EXPECT_EQ(state.view.side_tab, "Review");
  RunScriptLine(state, "help on", {});
  EXPECT_TRUE(state.view.show_help);
  EXPECT_NE(message("review sideways").find("expected 'review next|prev'"), std::string::npos);
}

// Tags from a script, as the Episodes tab sets them: on the current frame's
// episode; a key alone removes the tag.
TEST(Script, TagSetsAndRemovesEpisodeTags) {
  egonav::testing::TempDir dir;
  dataset::SaveSession(testing::MakeSession(), dir / "s.json");
  AppState state;
  RunScriptLine(state, "open " + (dir / "s.json").string(), {});
  RunScriptLine(state, "tag fruit red apple", {});
  RunScriptLine(state, "tag condition NoD", {});
  EXPECT_EQ(state.doc->session.episodes[0].tags,
            (std::map<std::string, std::string>{{"condition", "NoD"}, {"fruit", "red apple"}}));
  RunScriptLine(state, "tag fruit", {});
  EXPECT_EQ(state.doc->session.episodes[0].tags, (std::map<std::string, std::string>{{"condition", "NoD"}}));
  EXPECT_NE(::egonav::testing::ErrorOf([&] { RunScriptLine(state, "tag fruit", {}); }).find("no tag 'fruit'"),
            std::string::npos);
  RunScriptLine(state, "undo", {});
  EXPECT_EQ(state.doc->session.episodes[0].tags.count("fruit"), 1u) << "one undo step per tag";
  RunScriptLine(state, "overlays off", {});
  EXPECT_FALSE(state.view.show_vo_status) << "every layer, the VO info too";
}

// Relabelling the item the queue is on removes it; the next N goes to the
// item after it (it had skipped that one: the position had stayed put while
// the items after it moved up).
TEST(Script, ReviewNextAfterFixingAnItemGoesToTheOneAfterIt) {
  egonav::testing::TempDir dir;
  dataset::Session s = testing::MakeSession();
  dataset::SaveSession(s, dir / "s.json");
  AppState state;
  RunScriptLine(state, "open " + (dir / "s.json").string(), {});
  RunScriptLine(state, "instruction Walk.", {});
  for (int k : {100, 300, 450})  // three flickering spans: a label change every 6 frames
    for (int i = 0; i < 4; ++i)
      RunScriptLine(state, "paint " + std::to_string(k + 6 * i) + " " + std::to_string(k + 6 * i + 6) +
                               (i % 2 ? " stop_straight" : " backward_straight"), {});
  const auto& q = state.derived.review;
  auto begins = [&] {
    std::vector<int64_t> b;
    for (const ReviewItem& item : q) b.push_back(item.range.begin);
    return b;
  };
  ASSERT_EQ(q.size(), 3u) << ::testing::PrintToString(begins());
  RunScriptLine(state, "review next", {});
  RunScriptLine(state, "review next", {});
  const ReviewItem second = q[1];
  EXPECT_EQ(state.view.frame, second.range.begin);
  RunScriptLine(state, "paint " + std::to_string(second.range.begin) + " " + std::to_string(second.range.end) +
                           " forward_straight", {});
  ASSERT_EQ(q.size(), 2u) << "the relabelled span no longer flickers";
  EXPECT_EQ(state.ReviewIndex(), kNoReviewItem) << "the item chosen has left the queue";
  RunScriptLine(state, "review next", {});
  EXPECT_EQ(state.view.frame, q[1].range.begin) << "the item after the one fixed, not the first";
  EXPECT_EQ(state.ReviewIndex(), 1u);
  RunScriptLine(state, "undo", {});
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(state.ReviewIndex(), 2u) << "the position follows the item when items before it come back";
  // The last item fixed, N goes round to the first, and says so.
  const ReviewItem last = q[2];
  RunScriptLine(state, "paint " + std::to_string(last.range.begin) + " " + std::to_string(last.range.end) +
                           " forward_straight", {});
  ASSERT_EQ(q.size(), 2u);
  RunScriptLine(state, "review next", {});
  EXPECT_EQ(state.ReviewIndex(), 0u);
  EXPECT_EQ(state.log.back(), "review queue: past the last item, back to the first");
  RunScriptLine(state, "undo", {});
  // With the queue filtered to the second episode, N stays in it.
  RunScriptLine(state, "split 250", {});
  RunScriptLine(state, "frame 300", {});
  state.view.review_episode_only = true;
  for (int i = 0; i < 3; ++i) {
    RunScriptLine(state, "review next", {});
    EXPECT_GE(state.view.frame, 250) << "an item of the other episode";
  }
}

// The review queue walked from a script, as N / P do: to each item's first
// frame, with the item selected.
TEST(Script, ReviewNextGoesToTheQueuesItems) {
  egonav::testing::TempDir dir;
  dataset::Session s = testing::MakeSession();
  for (int k : {100, 300})
    for (int i = k; i < k + 12; ++i) s.frames[i].vo.status = vo::FrameStatus::kFailed;
  dataset::SaveSession(s, dir / "s.json");
  AppState state;
  RunScriptLine(state, "open " + (dir / "s.json").string(), {});
  ASSERT_GE(state.derived.review.size(), 2u);
  EXPECT_EQ(state.ReviewIndex(), kNoReviewItem) << "no item is chosen on opening";
  // The first N goes to the first item (it had skipped it: item 0 counted as shown).
  const ReviewItem first = state.derived.review.front();
  RunScriptLine(state, "review next", {});
  EXPECT_EQ(state.view.frame, first.range.begin);
  ASSERT_TRUE(state.view.selection.has_value());
  EXPECT_EQ(*state.view.selection, first.range);
  RunScriptLine(state, "review prev", {});
  EXPECT_EQ(state.view.frame, state.derived.review.back().range.begin) << "P from the first wraps to the last";
  EXPECT_EQ(state.log.back(), "review queue: before the first item, on to the last") << "and says so";
  RunScriptLine(state, "review next", {});
  EXPECT_EQ(state.view.frame, first.range.begin);
  EXPECT_EQ(state.log.back(), "review queue: past the last item, back to the first");
  // P before any item was chosen goes to the last.
  AppState fresh;
  RunScriptLine(fresh, "open " + (dir / "s.json").string(), {});
  RunScriptLine(fresh, "review prev", {});
  EXPECT_EQ(fresh.ReviewIndex(), fresh.derived.review.size() - 1);
  // An episode without its instruction: the Episodes tab, and no selection
  // (the whole episode selected, the next digit key had relabelled all of it).
  s.episodes = {dataset::Episode{}};
  s.episodes[0].id = "ep000";
  s.episodes[0].range = s.FrameSpan();
  dataset::SaveSession(s, dir / "bare.json");
  AppState bare;
  RunScriptLine(bare, "open " + (dir / "bare.json").string(), {});
  RunScriptLine(bare, "select 10 20", {});
  const auto& q = bare.derived.review;
  const auto it = std::find_if(q.begin(), q.end(), [](const ReviewItem& i) { return i.kind == ReviewKind::kNoInstruction; });
  ASSERT_NE(it, q.end());
  for (size_t k = 0; k <= static_cast<size_t>(it - q.begin()); ++k) RunScriptLine(bare, "review next", {});
  EXPECT_EQ(bare.ReviewIndex(), static_cast<size_t>(it - q.begin()));
  EXPECT_FALSE(bare.view.selection.has_value());
  EXPECT_EQ(bare.view.side_tab, "Episodes");
  // The next item, a span, brings the queue back (the Episodes tab had stayed in front).
  RunScriptLine(bare, "review next", {});
  EXPECT_TRUE(bare.view.selection.has_value());
  EXPECT_EQ(bare.view.side_tab, "Review");
}

TEST(Script, ErrorsNameFileAndLine) {
  egonav::testing::TempDir dir;
  std::ofstream(dir / "bad.txt") << "frame 10\n";
  AppState state;
  try {
    RunScript(state, dir / "bad.txt", {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(egonav::testing::ErrorOf([&] { RunScript(state, dir.path(), {}); }),
            "script: " + dir.path().string() + ": is a folder, not a script file")
      << "a folder had run as an empty script";
  // Said once, in the script's terms: the line as written, then the problem.
  dataset::SaveSession(testing::MakeSession(), dir / "s.json");
  std::ofstream(dir / "set.txt") << "open " << (dir / "s.json").string() << "\nset kalman_q -1\n";
  EXPECT_EQ(egonav::testing::ErrorOf([&] { RunScript(state, dir / "set.txt", {}); }),
            "script: " + (dir / "set.txt").string() + ":2: set kalman_q -1: must be > 0");
  // Warnings name the file and line too; a process output folder opens its session.
  std::filesystem::create_directories(dir / "out");
  dataset::SaveSession(testing::MakeSession(), dir / "out" / "session.json");
  std::ofstream(dir / "warn.txt") << "open " << (dir / "out").string() << "\nset forward_threshold 1.5\nsave\n";
  std::vector<std::string> warnings;
  AppState fresh;
  RunScript(fresh, dir / "warn.txt", {.warning = [&](const std::string& w) { warnings.push_back(w); }});
  ASSERT_TRUE(fresh.doc.has_value());
  EXPECT_EQ(fresh.doc->path, dir / "out" / "session.json");
  ASSERT_GE(warnings.size(), 2u);
  // The fixture's video is nowhere: said as the studio's status bar says it.
  EXPECT_EQ(warnings[0], (dir / "warn.txt").string() + ":1: open " + (dir / "out").string() +
                             ": video not found: /nonexistent/walk.mp4");
  EXPECT_EQ(warnings[1].rfind((dir / "warn.txt").string() + ":2: set forward_threshold 1.5: ", 0), 0u) << warnings[1];
  std::ofstream(dir / "unknown.txt") << "set kalman_qq 1\n";
  EXPECT_EQ(egonav::testing::ErrorOf([&] { RunScript(state, dir / "unknown.txt", {}); }),
            "script: " + (dir / "unknown.txt").string() +
                ":1: set kalman_qq 1: unknown motion parameter 'kalman_qq' (expected a field of the preset)");
}

}  // namespace
}  // namespace egonav::ui
