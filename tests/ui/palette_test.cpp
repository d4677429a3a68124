// The action strip's lanes sit side by side: a VO status must not be read as
// an action, nor one action as another.
#include <cmath>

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

}  // namespace
}  // namespace egonav::ui
