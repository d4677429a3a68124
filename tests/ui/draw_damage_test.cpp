// The damage tracker on real ImGui draw data (an ImGui context without GL):
// what changed is found, what did not change is left alone.
#include <gtest/gtest.h>
#include <imgui.h>

#include <functional>
#include <string>

#include "ui/gfx/draw_damage.h"
#include "ui/gfx/texture_registry.h"

namespace egonav::ui {
namespace {

int64_t Area(const std::vector<PixelRect>& rects) {
  int64_t a = 0;
  for (const PixelRect& r : rects) a += r.area();
  return a;
}

bool Covers(const std::vector<PixelRect>& rects, int x, int y) {
  for (const PixelRect& r : rects)
    if (x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1) return true;
  return false;
}

// An ImGui context with a built font atlas and no renderer: frames produce
// draw data that nobody draws.
class ImGuiFrames {
 public:
  ImGuiFrames() {
    context_ = ImGui::CreateContext();
    ImGui::SetCurrentContext(context_);
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(800, 600);
    unsigned char* pixels;
    int w, h;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(intptr_t{1}));
  }
  ~ImGuiFrames() { ImGui::DestroyContext(context_); }
  const ImDrawData& Frame(const std::function<void()>& draw) {
    ImGui::NewFrame();
    draw();
    ImGui::Render();
    return *ImGui::GetDrawData();
  }

 private:
  ImGuiContext* context_;
};

// A window at a fixed place holding a coloured box at `box_x` and a text line.
void Window(float box_x, const std::string& text, ImTextureID image = nullptr) {
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(800, 600));
  ImGui::Begin("w", nullptr, ImGuiWindowFlags_NoDecoration);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(ImVec2(box_x, 300), ImVec2(box_x + 20, 320), IM_COL32(255, 0, 0, 255));
  ImGui::SetCursorScreenPos(ImVec2(100, 100));
  ImGui::TextUnformatted(text.c_str());
  ImGui::SetCursorScreenPos(ImVec2(100, 200));
  ImGui::TextUnformatted("a line that never changes");
  if (image) dl->AddImage(image, ImVec2(500, 400), ImVec2(600, 450));
  ImGui::End();
}

TEST(DrawDamage, FirstFrameIsWholeThenAnUnchangedFrameIsNothing) {
  ImGuiFrames imgui;
  DrawDamage damage;
  auto rects = damage.Update(imgui.Frame([] { Window(50, "frame 10"); }));
  ASSERT_EQ(rects.size(), 1u);
  EXPECT_EQ(rects[0], (PixelRect{0, 0, 800, 600}));
  EXPECT_TRUE(damage.Update(imgui.Frame([] { Window(50, "frame 10"); })).empty());
  damage.Invalidate();
  EXPECT_EQ(Area(damage.Update(imgui.Frame([] { Window(50, "frame 10"); }))), 800 * 600);
}

TEST(DrawDamage, AMovedBoxDamagesWhereItWasAndWhereItIsOnly) {
  ImGuiFrames imgui;
  DrawDamage damage;
  damage.Update(imgui.Frame([] { Window(50, "frame 10"); }));
  const auto rects = damage.Update(imgui.Frame([] { Window(60, "frame 10"); }));
  EXPECT_TRUE(Covers(rects, 50, 300));   // old left edge
  EXPECT_TRUE(Covers(rects, 79, 319));   // new right edge
  EXPECT_FALSE(Covers(rects, 49, 310));  // left of both
  EXPECT_FALSE(Covers(rects, 81, 310));  // right of both
  EXPECT_FALSE(Covers(rects, 110, 105)); // the text
  EXPECT_LE(Area(rects), 30 * 20);
}

TEST(DrawDamage, TextGrowingByAGlyphDamagesItsLineNotTheTextAfterIt) {
  ImGuiFrames imgui;
  DrawDamage damage;
  damage.Update(imgui.Frame([] { Window(50, "frame 99"); }));
  const auto rects = damage.Update(imgui.Frame([] { Window(50, "frame 100"); }));
  ASSERT_FALSE(rects.empty());
  for (const PixelRect& r : rects) {  // within the changed line (ImGui's line is ~13 px high at y 100)
    EXPECT_GE(r.y0, 98);
    EXPECT_LE(r.y1, 118);
  }
  EXPECT_FALSE(Covers(rects, 110, 205));  // the unchanged line drawn after it
  EXPECT_FALSE(Covers(rects, 60, 310));   // the box drawn before it
}

TEST(DrawDamage, NewTextureContentDamagesTheImageThatShowsIt) {
  ImGuiFrames imgui;
  DrawDamage damage;
  const auto image = reinterpret_cast<ImTextureID>(intptr_t{12345});
  NoteTextureContentChanged(12345, true);
  damage.Update(imgui.Frame([&] { Window(50, "frame 10", image); }));
  EXPECT_TRUE(damage.Update(imgui.Frame([&] { Window(50, "frame 10", image); })).empty());
  NoteTextureContentChanged(12345, true);  // same geometry, new pixels
  const auto rects = damage.Update(imgui.Frame([&] { Window(50, "frame 10", image); }));
  ASSERT_EQ(rects.size(), 1u);
  EXPECT_EQ(rects[0], (PixelRect{500, 400, 600, 450}));
}

TEST(DrawDamage, AWindowOpeningOnTopDamagesItsRectangleOnly) {
  ImGuiFrames imgui;
  DrawDamage damage;
  auto with_popup = [](bool open) {
    Window(50, "frame 10");
    if (!open) return;
    ImGui::SetNextWindowPos(ImVec2(300, 50));
    ImGui::SetNextWindowSize(ImVec2(100, 60));
    ImGui::Begin("popup", nullptr, ImGuiWindowFlags_NoDecoration);
    ImGui::TextUnformatted("hello");
    ImGui::End();
  };
  damage.Update(imgui.Frame([&] { with_popup(false); }));
  // Within the window and its border (half a pixel each side, rounded out).
  auto within_popup = [](const std::vector<PixelRect>& rects) {
    for (const PixelRect& r : rects)
      if (!(Intersect(r, {298, 48, 402, 112}) == r)) return false;
    return true;
  };
  auto rects = damage.Update(imgui.Frame([&] { with_popup(true); }));
  EXPECT_TRUE(Covers(rects, 350, 80));
  EXPECT_TRUE(within_popup(rects));
  rects = damage.Update(imgui.Frame([&] { with_popup(false); }));  // closed again: where it was
  EXPECT_TRUE(Covers(rects, 350, 80));
  EXPECT_TRUE(within_popup(rects));
}

TEST(DamageRegion, KeepsRectanglesDisjointAndWithinTheLimit) {
  DamageRegion region({0, 0, 1000, 1000}, 3);
  region.Add({10, 10, 20, 20});
  region.Add({15, 15, 30, 30});  // overlaps the first: merged
  ASSERT_EQ(region.rects().size(), 1u);
  EXPECT_EQ(region.rects()[0], (PixelRect{10, 10, 30, 30}));
  region.Add({100, 100, 110, 110});
  region.Add({500, 500, 510, 510});
  region.Add({900, 900, 1200, 905});  // clipped to the bounds
  EXPECT_LE(region.rects().size(), 3u);
  for (size_t i = 0; i < region.rects().size(); ++i)
    for (size_t j = i + 1; j < region.rects().size(); ++j)
      EXPECT_TRUE(Intersect(region.rects()[i], region.rects()[j]).empty());
  for (auto [x, y] : {std::pair{12, 12}, {29, 29}, {105, 105}, {505, 505}, {999, 904}})
    EXPECT_TRUE(Covers(region.rects(), x, y)) << x << "," << y;
  EXPECT_FALSE(Covers(region.rects(), 1000, 904));
}

}  // namespace
}  // namespace egonav::ui
