// Session edits as commands: each applied, checked, undone, checked again.
#include <gtest/gtest.h>

#include "core/util/error.h"
#include "tests/ui/session_fixture.h"
#include "ui/commands/session_commands.h"
#include "ui/commands/undo_stack.h"

namespace egonav::ui {
namespace {

using dataset::FrameRange;
using testing::kBackRight;
using testing::kForward;
using testing::kForwardLeft;
using testing::kStop;

TEST(SubtractRange, SplitsStraddlingCorrectionsAndKeepsOrder) {
  std::vector<dataset::LabelCorrection> c = {{{0, 100}, kStop}, {{40, 60}, kBackRight}, {{200, 300}, kStop}};
  auto out = SubtractRange(c, {50, 250});
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0], (dataset::LabelCorrection{{0, 50}, kStop}));
  EXPECT_EQ(out[1], (dataset::LabelCorrection{{40, 50}, kBackRight}));
  EXPECT_EQ(out[2], (dataset::LabelCorrection{{250, 300}, kStop}));
}

TEST(SessionCommands, ClearReturnsFramesToAutomaticAndUndoRestores) {
  dataset::Session s = testing::MakeSession();
  UndoStack undo;
  undo.Push(std::make_unique<PaintActionCommand>(FrameRange{0, 100}, kStop), s);
  undo.Push(std::make_unique<PaintActionCommand>(FrameRange{40, 60}, kBackRight), s);
  undo.Push(ClearCorrections({30, 70}), s);
  EXPECT_EQ(s.FinalAction(20), kStop);
  EXPECT_EQ(s.FinalAction(50), kForward);  // automatic again
  EXPECT_EQ(s.SourceOf(50), dataset::LabelSource::kAutomatic);
  EXPECT_EQ(s.FinalAction(80), kStop);
  undo.Undo(s);
  EXPECT_EQ(s.FinalAction(50), kBackRight);
  EXPECT_EQ(s.FinalAction(35), kStop);
}

TEST(SessionCommands, InstructionPromptsAndTags) {
  dataset::Session s = testing::MakeSession();
  UndoStack undo;
  undo.Push(SetInstruction(s, 0, "Move to find a red apple in the room."), s);
  EXPECT_EQ(s.episodes[0].instruction, "Move to find a red apple in the room.");
  undo.Push(SetPrompts(s, 0, {{{10, 200}, "go to the table"}}), s);
  ASSERT_EQ(s.episodes[0].prompts.size(), 1u);
  undo.Push(SetTags(s, 0, {{"fruit", "apple"}, {"source", "human"}}), s);
  EXPECT_EQ(s.episodes[0].tags.at("fruit"), "apple");
  EXPECT_THROW(SetPrompts(s, 0, {{{500, 9000}, "outside"}}), Error);
  undo.Undo(s);
  EXPECT_TRUE(s.episodes[0].tags.empty());
  undo.Undo(s);
  EXPECT_TRUE(s.episodes[0].prompts.empty());
  undo.Undo(s);
  EXPECT_EQ(s.episodes[0].instruction, "Walk to the door.");
  // The history says what each edit did, with its text and frames.
  const auto history = undo.History();
  EXPECT_EQ(history[0], "set instruction of ep000 to \"Move to find a red apple in the room.\"");
  EXPECT_EQ(history[1], "add prompt \"go to the table\" 10-199 of ep000");
  EXPECT_EQ(history[2], "set tags of ep000") << "two tags at once";
  undo.Redo(s);
  undo.Redo(s);
  EXPECT_EQ(SetPrompts(s, 0, {{{10, 200}, "go to the red table"}})->Describe(),
            "change prompt to \"go to the red table\" 10-199 of ep000");
  EXPECT_EQ(SetPrompts(s, 0, {})->Describe(), "remove prompt \"go to the table\" 10-199 of ep000");
  EXPECT_EQ(SetTags(s, 0, {{"fruit", "red apple"}})->Describe(), "set tag fruit = red apple of ep000");
  undo.Redo(s);
  EXPECT_EQ(SetTags(s, 0, {{"fruit", "apple"}})->Describe(), "remove tag source of ep000");
  EXPECT_EQ(SetInstruction(s, 0, std::string(60, 'a'))->Describe(),
            "set instruction of ep000 to \"" + std::string(40, 'a') + "...\"");
}

TEST(SessionCommands, TrimAndSplitEpisodes) {
  dataset::Session s = testing::MakeSession();
  UndoStack undo;
  s.episodes[0].prompts = {{{0, 20}, "wait"}, {{25, 100}, "go"}};
  undo.Push(TrimEpisode(s, 0, {30, 450}), s);
  EXPECT_EQ(s.episodes[0].range, (FrameRange{30, 450}));
  EXPECT_EQ(undo.History().back(), "trim ep000 to 30-449 (drops 1 prompt)") << "a prompt outside is said to go";
  EXPECT_THROW(TrimEpisode(s, 0, {30, 100000}), Error);
  EXPECT_THROW(TrimEpisode(s, 3, {30, 40}), Error);
  undo.Push(SplitEpisode(s, 0, 200), s);
  ASSERT_EQ(s.episodes.size(), 2u);
  EXPECT_EQ(s.episodes[0].range, (FrameRange{30, 200}));
  EXPECT_EQ(s.episodes[1].range, (FrameRange{200, 450}));
  EXPECT_NE(s.episodes[1].id, s.episodes[0].id);
  EXPECT_EQ(s.episodes[1].instruction, s.episodes[0].instruction);
  EXPECT_THROW(SplitEpisode(s, 0, 30), Error);
  undo.Undo(s);
  ASSERT_EQ(s.episodes.size(), 1u);
  undo.Undo(s);
  EXPECT_EQ(s.episodes[0].range, (FrameRange{0, 600}));
}

TEST(SessionCommands, MotionParametersRecomputeKeepsCorrectionsAndUndoRestoresLabels) {
  dataset::Session s = testing::MakeSession();
  ASSERT_EQ(s.FinalAction(260), kForwardLeft);  // the synthetic left turn
  const auto automatic_before = s.FinalActions();
  const double threshold_before = s.motion.turn_threshold;
  UndoStack undo;
  undo.Push(std::make_unique<PaintActionCommand>(FrameRange{100, 150}, kBackRight), s);
  motion::MotionOptions o = s.motion;
  o.turn_threshold = 1.4;  // above the 1 rad/s turn: no turn any more
  undo.Push(std::make_unique<SetMotionOptionsCommand>(o, "turn threshold"), s);
  EXPECT_DOUBLE_EQ(s.motion.turn_threshold, 1.4);
  EXPECT_EQ(s.FinalAction(260), kForward);
  EXPECT_EQ(s.FinalAction(120), kBackRight);  // correction kept
  ASSERT_EQ(s.corrections.size(), 1u);
  undo.Undo(s);
  EXPECT_DOUBLE_EQ(s.motion.turn_threshold, threshold_before);
  EXPECT_EQ(s.FinalAction(260), kForwardLeft);
  undo.Undo(s);
  EXPECT_EQ(s.FinalActions(), automatic_before);
}

TEST(SessionCommands, SliderDragInAGroupIsOneEntryWithTheFirstBefore) {
  dataset::Session s = testing::MakeSession();
  const double threshold_before = s.motion.turn_threshold;
  UndoStack undo;
  undo.BeginGroup("drag turn threshold");
  for (double thr : {0.3, 0.6, 0.9, 1.2, 1.4}) {
    motion::MotionOptions o = s.motion;
    o.turn_threshold = thr;
    undo.Push(std::make_unique<SetMotionOptionsCommand>(o), s);
  }
  undo.EndGroup();
  EXPECT_EQ(undo.size(), 1u);
  char expected[96];
  std::snprintf(expected, sizeof expected, "change motion parameters (turn_threshold %s -> 1.4)",
                nlohmann::json(threshold_before).dump().c_str());
  EXPECT_EQ(undo.History()[0], expected) << "the value before the drag and the one after";
  EXPECT_EQ(s.FinalAction(260), kForward);
  undo.Undo(s);
  EXPECT_DOUBLE_EQ(s.motion.turn_threshold, threshold_before);
  EXPECT_EQ(s.FinalAction(260), kForwardLeft);
}

TEST(SessionCommands, InvalidMotionOptionsAreRejectedBeforeApplying) {
  motion::MotionOptions o;
  o.median_window_frames = 4;  // must be odd
  EXPECT_THROW(SetMotionOptionsCommand{o}, Error);
}

}  // namespace
}  // namespace egonav::ui
