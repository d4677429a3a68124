// Word wrap of the instruction box (ui/panels/soft_wrap.h), with one pixel per
// byte: lines within the width, the instruction kept as one paragraph.
#include <gtest/gtest.h>

#include "ui/panels/soft_wrap.h"

namespace egonav::ui {
namespace {

const TextWidth kOnePxPerByte = [](std::string_view s) { return static_cast<float>(s.size()); };

TEST(SoftWrap, BreaksAtTheLastSpaceThatFits) {
  const std::string text = "Move to find a red apple in the room.";
  const std::string shown = SoftWrap(text, kOnePxPerByte, 12);
  EXPECT_EQ(shown, "Move to find\na red apple\nin the room.");
  EXPECT_EQ(Flattened(shown), text);
  EXPECT_EQ(SoftWrap(text, kOnePxPerByte, 100), text) << "it fits: no break";
  EXPECT_EQ(SoftWrap("a supercalifragilistic word", kOnePxPerByte, 10), "a\nsupercalifragilistic\nword")
      << "a word wider than the box stays whole";
}

// As one types, the text is wrapped again from its flat form: the same
// length (the box's cursor stays), and a line break pasted, undone or made by
// Enter elsewhere is a space, never stored.
TEST(SoftWrap, EditsAreWrappedAgainAsOneParagraph) {
  const std::string text = "Move to find a red apple in the room.";
  const std::string typed_in_front = "Now " + SoftWrap(text, kOnePxPerByte, 12);
  const std::string again = SoftWrap(Flattened(typed_in_front), kOnePxPerByte, 12);
  EXPECT_EQ(again.size(), typed_in_front.size());
  EXPECT_EQ(again, "Now Move to\nfind a red\napple in the\nroom.");
  EXPECT_EQ(Flattened("Go to the door.\r\nStop there."), "Go to the door.  Stop there.");
  EXPECT_EQ(Flattened(SoftWrap(Flattened("pick up the\nred cup"), kOnePxPerByte, 40)), "pick up the red cup");
}

}  // namespace
}  // namespace egonav::ui
