#include "ui/model/vo_info.h"

#include <gtest/gtest.h>

namespace egonav::ui {
namespace {

// Frames 0..3 at stride 2: 0 and 2 measured, 1 and 3 interpolated.
dataset::Session StridedSession() {
  dataset::Session s;
  for (int64_t i = 0; i < 4; ++i) {
    dataset::FrameRecord f;
    f.index = 100 + i;
    f.t_s = i / 60.0;
    f.vo.measured = i % 2 == 0;
    f.vo.keyframe = 100;
    f.vo.status = vo::FrameStatus::kPureRotation;
    if (f.vo.measured) {
      f.vo.matches = 980 + static_cast<int>(i);
      f.vo.inliers = 900 + static_cast<int>(i);
      f.vo.parallax_px = 0.5 + static_cast<double>(i);
    }
    s.frames.push_back(f);
  }
  return s;
}

TEST(VoInfo, AMeasuredFrameShowsItsOwnCounts) {
  const dataset::Session s = StridedSession();
  const std::string text = VoInfoText(s, 2, nullptr);
  EXPECT_NE(text.find("frame 102 "), std::string::npos) << text;
  EXPECT_NE(text.find("matches 982   inliers 902 (92%)\nparallax 2.5 px"), std::string::npos) << text;
  EXPECT_EQ(text.find("interpolated"), std::string::npos) << text;
}

// The overlay drawn over an interpolated frame is its measured neighbour's:
// the counts are that frame's, named, never this frame's zeros beside them.
TEST(VoInfo, AnInterpolatedFrameShowsTheCountsOfTheOverlaysFrameNamingIt) {
  const dataset::Session s = StridedSession();
  const VoInfoOverlay drawn{.frame = 102, .keyframe = 100, .matches = 982, .inliers = 902, .from_log = true};
  const std::string text = VoInfoText(s, 3, &drawn);
  EXPECT_NE(text.find("(interpolated: frame stride)"), std::string::npos) << text;
  EXPECT_NE(text.find("matches 982   inliers 902 (92%)   (frame 102)\nparallax 2.5 px"), std::string::npos) << text;
  EXPECT_NE(text.find("overlay: frame 102 vs keyframe 100"), std::string::npos) << text;
  EXPECT_EQ(text.find("matches 0"), std::string::npos) << text;
}

TEST(VoInfo, AnInterpolatedFrameWithoutOverlayShowsNoCounts) {
  const dataset::Session s = StridedSession();
  const std::string text = VoInfoText(s, 1, nullptr);
  EXPECT_NE(text.find("matches -   inliers -\nparallax -"), std::string::npos) << text;
  EXPECT_TRUE(VoInfoText(s, 9, nullptr).empty());
}

}  // namespace
}  // namespace egonav::ui
