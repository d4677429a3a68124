// The action strip's lanes sit side by side: a VO status must not be read as
// an action, nor one action as another.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "ui/gfx/palette.h"

namespace egonav::ui {
namespace {

double RgbDistance(uint32_t a, uint32_t b) {
  uint8_t ra, ga, ba, rb, gb, bb;
  ColorToRgb(a, ra, ga, ba);
  ColorToRgb(b, rb, gb, bb);
  return std::hypot(std::hypot(ra - rb, ga - gb), ba - bb);
}

TEST(Palette, VoStatusesAndActionsAreTellableApart) {
  constexpr int kActions = 9, kStatuses = 5;
  for (int s = 0; s < kStatuses; ++s)
    for (int a = 0; a < kActions; ++a)
      EXPECT_GT(RgbDistance(VoStatusColor(s), ActionColor(a)), 55.0) << "status " << s << " vs action " << a;
  for (int s = 0; s < kStatuses; ++s)
    for (int t = s + 1; t < kStatuses; ++t)
      EXPECT_GT(RgbDistance(VoStatusColor(s), VoStatusColor(t)), 55.0) << "status " << s << " vs " << t;
  for (int a = 0; a < kActions; ++a)
    for (int b = a + 1; b < kActions; ++b)
      EXPECT_GT(RgbDistance(ActionColor(a), ActionColor(b)), 40.0) << "action " << a << " vs " << b;
}

// The VO lane's tooltip names its colours: each name fits the colour drawn
// (it had said red for failed, which the lane draws white).
TEST(Palette, VoStatusColourNamesFitTheColours) {
  const std::map<std::string, std::function<bool(int, int, int)>> fits = {
      {"dim green", [](int r, int g, int b) { return g > r && g > b && g < 140; }},
      {"amber", [](int r, int g, int b) { return r > 150 && g > 110 && b < 0.6 * r; }},
      {"teal", [](int r, int g, int b) { return g > 150 && b > 150 && r < 0.5 * g; }},
      {"brown", [](int r, int g, int b) { return r > g && g > b && r < 160; }},
      {"white", [](int r, int g, int b) { return std::min({r, g, b}) > 220; }},
  };
  for (int status = 0; status < 5; ++status) {
    uint8_t r, g, b;
    ColorToRgb(VoStatusColor(status), r, g, b);
    const auto it = fits.find(VoStatusColorName(status));
    ASSERT_NE(it, fits.end()) << VoStatusColorName(status);
    EXPECT_TRUE(it->second(r, g, b)) << VoStatusColorName(status) << " for " << int(r) << "," << int(g) << "," << int(b);
  }
}

}  // namespace
}  // namespace egonav::ui
