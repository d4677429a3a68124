// Undo stack semantics: push/undo/redo, redo tail, groups folding a stroke,
// clean mark, history, revisions.
#include <gtest/gtest.h>

#include "core/util/error.h"
#include "tests/ui/session_fixture.h"
#include "ui/commands/session_commands.h"
#include "ui/commands/undo_stack.h"

namespace egonav::ui {
namespace {

using testing::kBackRight;
using testing::kForward;
using testing::kStop;

TEST(UndoStack, PaintUndoRedoChangesTheFinalLabel) {
  dataset::Session s = testing::MakeSession();
  ASSERT_EQ(s.FinalAction(100), kForward);
  UndoStack undo;
  undo.Push(std::make_unique<PaintActionCommand>(dataset::FrameRange{90, 120}, kStop), s);
  EXPECT_EQ(s.FinalAction(100), kStop);
  EXPECT_EQ(s.SourceOf(100), dataset::LabelSource::kManual);
  EXPECT_EQ(s.FinalAction(120), kForward);  // half-open range
  ASSERT_TRUE(undo.Undo(s));
  EXPECT_EQ(s.FinalAction(100), kForward);
  EXPECT_TRUE(s.corrections.empty());
  EXPECT_FALSE(undo.Undo(s));
  ASSERT_TRUE(undo.Redo(s));
  EXPECT_EQ(s.FinalAction(100), kStop);
  EXPECT_FALSE(undo.Redo(s));
}

TEST(UndoStack, PushAfterUndoDropsTheRedoTail) {
  dataset::Session s = testing::MakeSession();
  UndoStack undo;
  undo.Push(std::make_unique<PaintActionCommand>(dataset::FrameRange{0, 10}, kStop), s);
  undo.Push(std::make_unique<PaintActionCommand>(dataset::FrameRange{10, 20}, kStop), s);
  undo.Undo(s);
  undo.Push(std::make_unique<PaintActionCommand>(dataset::FrameRange{30, 40}, kBackRight), s);
  EXPECT_FALSE(undo.CanRedo());
  ASSERT_EQ(undo.History().size(), 2u);
  EXPECT_EQ(undo.History()[1], "paint backward_right 30-39") << "first and last frame, as everywhere in the studio";
  EXPECT_EQ(s.FinalAction(15), kForward);
  EXPECT_EQ(s.FinalAction(35), kBackRight);
}

TEST(UndoStack, GroupFoldsAStrokeIntoOneEntryAndOneCorrection) {
  dataset::Session s = testing::MakeSession();
  UndoStack undo;
  undo.BeginGroup("paint stroke");
  for (int64_t f = 50; f < 150; f += 2)  // mouse moves two frames per event
    undo.Push(std::make_unique<PaintActionCommand>(dataset::FrameRange{f, f + 2}, kStop), s);
  undo.EndGroup();
  EXPECT_EQ(undo.size(), 1u);
  EXPECT_EQ(undo.History()[0], "paint stop_straight 50-149") << "the merged stroke's own words, with its frames";
  ASSERT_EQ(s.corrections.size(), 1u);
  EXPECT_EQ(s.corrections[0].range, (dataset::FrameRange{50, 150}));
  undo.Undo(s);
  EXPECT_TRUE(s.corrections.empty());
  undo.Redo(s);
  ASSERT_EQ(s.corrections.size(), 1u);
  EXPECT_EQ(s.corrections[0].range, (dataset::FrameRange{50, 150}));
}

TEST(UndoStack, StrokeChangingActionKeepsBothParts) {
  dataset::Session s = testing::MakeSession();
  UndoStack undo;
  undo.BeginGroup("paint stroke");
  undo.Push(std::make_unique<PaintActionCommand>(dataset::FrameRange{10, 20}, kStop), s);
  undo.Push(std::make_unique<PaintActionCommand>(dataset::FrameRange{20, 30}, kBackRight), s);
  undo.Push(std::make_unique<PaintActionCommand>(dataset::FrameRange{30, 40}, kBackRight), s);
  undo.EndGroup();
  ASSERT_EQ(s.corrections.size(), 2u);
  EXPECT_EQ(s.FinalAction(15), kStop);
  EXPECT_EQ(s.FinalAction(39), kBackRight);
  undo.Undo(s);
  EXPECT_TRUE(s.corrections.empty());
}

TEST(UndoStack, CleanMarkFollowsSaveUndoAndBranching) {
  dataset::Session s = testing::MakeSession();
  UndoStack undo;
  EXPECT_TRUE(undo.IsClean());
  undo.Push(std::make_unique<PaintActionCommand>(dataset::FrameRange{0, 10}, kStop), s);
  EXPECT_FALSE(undo.IsClean());
  undo.MarkClean();
  EXPECT_TRUE(undo.IsClean());
  undo.Undo(s);
  EXPECT_FALSE(undo.IsClean());
  undo.Redo(s);
  EXPECT_TRUE(undo.IsClean());
  undo.Undo(s);
  undo.Push(std::make_unique<PaintActionCommand>(dataset::FrameRange{0, 10}, kBackRight), s);
  EXPECT_FALSE(undo.IsClean());  // the saved state is no longer reachable
  undo.Undo(s);
  EXPECT_FALSE(undo.IsClean());
}

TEST(UndoStack, JumpToAndRevisionCounter) {
  dataset::Session s = testing::MakeSession();
  UndoStack undo;
  const uint64_t r0 = undo.revision();
  for (int i = 0; i < 4; ++i)
    undo.Push(std::make_unique<PaintActionCommand>(dataset::FrameRange{i * 10, i * 10 + 10}, kStop), s);
  EXPECT_EQ(undo.revision(), r0 + 4);
  undo.JumpTo(1, s);
  EXPECT_EQ(undo.applied(), 1u);
  EXPECT_EQ(s.corrections.size(), 1u);
  undo.JumpTo(4, s);
  EXPECT_EQ(s.corrections.size(), 4u);
  // Inside an open group (a drag in progress) it does nothing; it had spun for ever.
  undo.BeginGroup("drag");
  undo.JumpTo(0, s);
  EXPECT_EQ(undo.applied(), 4u);
  undo.EndGroup();
  undo.JumpTo(0, s);
  EXPECT_EQ(undo.applied(), 0u);
}

TEST(UndoStack, FailingApplyRecordsNothing) {
  dataset::Session s = testing::MakeSession();
  UndoStack undo;
  EXPECT_THROW(undo.Push(TrimEpisode(s, 0, {100, 50}), s), Error);
  EXPECT_EQ(undo.size(), 0u);
}

}  // namespace
}  // namespace egonav::ui
