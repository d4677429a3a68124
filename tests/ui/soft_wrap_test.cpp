// Word wrap of the instruction box (ui/panels/soft_wrap.h), with one pixel per
// byte: lines within the width, the text kept as typed.
#include <gtest/gtest.h>

#include "ui/panels/soft_wrap.h"

namespace egonav::ui {
namespace {

const TextWidth kOnePxPerByte = [](std::string_view s) { return static_cast<float>(s.size()); };

TEST(SoftWrap, BreaksAtTheLastSpaceThatFitsAndKeepsTheText) {
  const std::string text = "Move to find a red apple in the room.";
  const SoftWrapped w = SoftWrap(text, kOnePxPerByte, 12);
  EXPECT_EQ(w.shown, "Move to find\na red apple\nin the room.");
  EXPECT_EQ(w.soft, (std::vector<size_t>{12, 24}));
  EXPECT_EQ(Unwrapped(w), text);
  EXPECT_EQ(SoftWrap(text, kOnePxPerByte, 100).shown, text) << "it fits: no break";
}

TEST(SoftWrap, KeepsTheUsersLineBreaksAndLongWordsWhole) {
  const SoftWrapped typed = SoftWrap("Go to the door.\nStop there.", kOnePxPerByte, 40);
  EXPECT_EQ(typed.shown, "Go to the door.\nStop there.");
  EXPECT_TRUE(typed.soft.empty());
  EXPECT_EQ(Unwrapped(typed), "Go to the door.\nStop there.") << "a line break typed is the text's";
  const SoftWrapped word = SoftWrap("a supercalifragilistic word", kOnePxPerByte, 10);
  EXPECT_EQ(word.shown, "a\nsupercalifragilistic\nword");
  EXPECT_EQ(Unwrapped(word), "a supercalifragilistic word");
}

// As one types, the breaks move; the text keeps its length (the box's cursor
// stays put), soft breaks are never taken for typed ones, and a typed line
// break stays one.
TEST(SoftWrap, RewrapAfterAnEditCarriesTheSoftBreaks) {
  const std::string text = "Move to find a red apple in the room.";
  const SoftWrapped before = SoftWrap(text, kOnePxPerByte, 12);
  const std::string typed_in_front = "Now " + before.shown;  // "Now Move to find\na red ..."
  const SoftWrapped after = Rewrap(before, typed_in_front, kOnePxPerByte, 12);
  EXPECT_EQ(after.shown.size(), typed_in_front.size());
  EXPECT_EQ(Unwrapped(after), "Now " + text);
  EXPECT_EQ(after.shown, "Now Move to\nfind a red\napple in the\nroom.");
  // A line break typed over the space after "find a": the text's own.
  std::string with_break = after.shown;
  const size_t space = with_break.find("a red") + 1;
  ASSERT_EQ(with_break[space], ' ');
  with_break[space] = '\n';
  const SoftWrapped hard = Rewrap(after, with_break, kOnePxPerByte, 12);
  EXPECT_EQ(Unwrapped(hard), "Now Move to find a\nred apple in the room.");
  // Deleting a soft break (backspace at a line's start) deletes the space it stands for.
  const SoftWrapped short_one = SoftWrap("go to the red door", kOnePxPerByte, 10);
  ASSERT_EQ(short_one.shown, "go to the\nred door");
  std::string joined = short_one.shown;
  joined.erase(9, 1);
  EXPECT_EQ(Unwrapped(Rewrap(short_one, joined, kOnePxPerByte, 10)), "go to thered door");
}

}  // namespace
}  // namespace egonav::ui
