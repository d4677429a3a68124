#include <algorithm>
#include <gtest/gtest.h>

#include "core/motion/motion_options.h"
#include "core/util/error.h"
#include "core/util/json_io.h"
#include "core/util/atomic_file.h"
#include "tests/test_support.h"

namespace egonav::motion {
namespace {

std::string ErrorOf(const nlohmann::json& j, const std::string& where = "preset.json") {
  return testing::ErrorOf([&] { MotionOptionsFromJson(j, where); });
}

TEST(MotionOptions, DefaultsPassCheckAndHaveNoWarnings) {
  MotionOptions o;
  EXPECT_NO_THROW(o.Check());
  EXPECT_TRUE(o.Warnings(60).empty());
  EXPECT_TRUE(o.Warnings(30).empty());
}

TEST(MotionOptions, JsonRoundTripKeepsEveryField) {
  MotionOptions o;
  o.name = "x";
  o.notes = "n";
  o.forward_signal = ForwardSignal::kUnitTranslationPerSecond;
  o.cosine_min_horizontal_norm = 0.7;
  o.cosine_gaze_tolerance_deg = 45;
  o.stop_turn_min_deg = 35;
  o.estimate_mounting = false;
  o.mounting_pitch_down_deg = 12;
  o.mounting_roll_deg = -3;
  o.v_clip_min = -2;
  o.v_clip_max = 3;
  o.w_clip_min_rad_s = -0.7;
  o.w_clip_max_rad_s = 0.8;
  o.median_window_frames = 7;
  o.median_centered = false;
  o.smoother = Smoother::kNone;
  o.kalman_q = 0.01;
  o.kalman_r = 0.2;
  o.forward_threshold = 1.5;
  o.backward_threshold = -1.7;
  o.turn_threshold = 0.004;
  o.turn_threshold_unit = TurnThresholdUnit::kRadPerFrame;
  o.turn_release_fraction = 0.6;
  o.walking_turn_hold_s = 0.3;
  o.min_run_frames = 6;
  o.frame_counts_fps = 50;
  o.forward_speed_m_s = 0.3;
  o.turn_rate_rad_s = 0.5;
  nlohmann::json j = ToJson(o);
  EXPECT_EQ(j.at("forward_signal"), "unit_translation_per_second");
  EXPECT_EQ(j.at("v_unit"), "unit_translations_per_s");
  EXPECT_EQ(j.at("smoother"), "none");
  EXPECT_EQ(j.at("turn_threshold_unit"), "rad_per_frame");
  MotionOptions back = MotionOptionsFromJson(j, "mem");
  EXPECT_EQ(ToJson(back), j);
}

TEST(MotionOptions, TypoIsAnErrorNamingFileAndField) {
  nlohmann::json j = ToJson(MotionOptions{});
  j["forward_treshold"] = 0.4;
  std::string e = ErrorOf(j, "/p/default.json");
  EXPECT_NE(e.find("/p/default.json"), std::string::npos) << e;
  EXPECT_NE(e.find("'forward_treshold' is not a known field"), std::string::npos) << e;
}

TEST(MotionOptions, BadEnumAndWrongTypeNameTheField) {
  std::string e = ErrorOf({{"smoother", "kalmann"}});
  EXPECT_NE(e.find("'smoother' has unknown value 'kalmann'"), std::string::npos) << e;
  EXPECT_NE(e.find("rts"), std::string::npos) << e;
  e = ErrorOf({{"kalman_q", "small"}});
  EXPECT_NE(e.find("'kalman_q' has the wrong type"), std::string::npos) << e;
  // A null had loaded as the built-in default: another preset in silence.
  e = ErrorOf({{"kalman_q", nullptr}});
  EXPECT_NE(e.find("'kalman_q' is null"), std::string::npos) << e;
  e = ErrorOf({{"smoother", nullptr}});
  EXPECT_NE(e.find("'smoother' is null"), std::string::npos) << e;
}

TEST(MotionOptions, CheckRejectsNonsenseNamingFieldAndFile) {
  EXPECT_NE(ErrorOf({{"median_window_frames", 4}}).find("'median_window_frames'"), std::string::npos);
  EXPECT_NE(ErrorOf({{"kalman_r", 0}}).find("'kalman_r' must be > 0"), std::string::npos);
  EXPECT_NE(ErrorOf({{"cosine_gaze_tolerance_deg", 90}}).find("'cosine_gaze_tolerance_deg' must be in [0, 85]"),
            std::string::npos);
  EXPECT_NE(ErrorOf({{"v_clip_min", 2}}).find("'v_clip_min'"), std::string::npos);
  EXPECT_NE(ErrorOf({{"backward_threshold", 0.6}}).find("'backward_threshold'"), std::string::npos);
  EXPECT_NE(ErrorOf({{"min_run_frames", 0}}).find("'min_run_frames'"), std::string::npos);
  EXPECT_NE(ErrorOf({{"turn_release_fraction", 0}}).find("'turn_release_fraction'"), std::string::npos);
  EXPECT_NE(ErrorOf({{"turn_release_fraction", 1.2}}).find("'turn_release_fraction'"), std::string::npos);
  EXPECT_NE(ErrorOf({{"walking_turn_hold_s", -0.1}}).find("'walking_turn_hold_s'"), std::string::npos);
  EXPECT_NE(ErrorOf({{"turn_threshold", -1}}).find("preset.json"), std::string::npos);
  EXPECT_NE(ErrorOf({{"frame_counts_fps", -60}}).find("'frame_counts_fps'"), std::string::npos);
}

TEST(MotionOptions, VUnitMustAgreeWithForwardSignal) {
  std::string e = ErrorOf({{"forward_signal", "cosine"}, {"v_unit", "unit_translations_per_s"}});
  EXPECT_NE(e.find("'v_unit'"), std::string::npos) << e;
  EXPECT_EQ(ErrorOf({{"forward_signal", "cosine"}, {"v_unit", "cosine"}}), "");
}

TEST(MotionOptions, TurnThresholdPerFrameIsConvertedWithFps) {
  MotionOptions o;
  o.turn_threshold = 0.003;
  o.turn_threshold_unit = TurnThresholdUnit::kRadPerFrame;
  EXPECT_DOUBLE_EQ(o.TurnThresholdRadPerSecond(60), 0.18);
  EXPECT_DOUBLE_EQ(o.TurnThresholdRadPerSecond(30), 0.09);
  o.turn_threshold_unit = TurnThresholdUnit::kRadPerSecond;
  EXPECT_DOUBLE_EQ(o.TurnThresholdRadPerSecond(60), 0.003);
}

TEST(MotionOptions, FrameCountsLastAsLongInSecondsAtOtherRates) {
  MotionOptions o;
  o.median_window_frames = 5;
  o.min_run_frames = 12;
  o.kalman_q = 0.002;
  o.frame_counts_fps = 60;
  const MotionOptions at30 = ScaledToFrameRate(o, 30), at120 = ScaledToFrameRate(o, 120);
  EXPECT_EQ(at30.median_window_frames, 3);
  EXPECT_EQ(at30.min_run_frames, 6);
  EXPECT_DOUBLE_EQ(at30.kalman_q, 0.008);  // sqrt(R/Q) frames halves: the same time constant in seconds
  EXPECT_DOUBLE_EQ(at30.frame_counts_fps, 30);
  EXPECT_EQ(at120.median_window_frames, 9);
  EXPECT_EQ(at120.min_run_frames, 24);
  EXPECT_DOUBLE_EQ(at120.kalman_q, 0.0005);
  EXPECT_DOUBLE_EQ(at30.kalman_r, o.kalman_r);
  EXPECT_EQ(ScaledToFrameRate(o, 10).median_window_frames, 1);  // under a frame each side: off
  EXPECT_EQ(ToJson(ScaledToFrameRate(o, 60)), ToJson(o));
  // A container's 60 fps, off in the 15th digit, is 60 fps: nothing is rescaled (kalman_q had moved in its last bits).
  EXPECT_EQ(ToJson(ScaledToFrameRate(o, 60.00000000000021)), ToJson(o));
  EXPECT_FALSE(SameFrameRate(59.94, 60));
  o.frame_counts_fps = 0;  // as given at every rate
  EXPECT_EQ(ToJson(ScaledToFrameRate(o, 30)), ToJson(o));
}

bool AnyContains(const std::vector<std::string>& v, const std::string& s) {
  for (const std::string& x : v)
    if (x.find(s) != std::string::npos) return true;
  return false;
}

TEST(MotionOptions, WarningsNameActionsThatCannotFire) {
  MotionOptions o;
  o.v_clip_max = 0.3;
  o.forward_threshold = 0.3;
  o.v_clip_min = -0.3;
  o.backward_threshold = -1.5;
  o.w_clip_min_rad_s = -0.5;
  o.w_clip_max_rad_s = 0.5;
  o.turn_threshold = 0.6;
  auto w = o.Warnings(60);
  EXPECT_TRUE(AnyContains(w, "forward can never fire")) << ::testing::PrintToString(w);
  EXPECT_TRUE(AnyContains(w, "backward can never fire"));
  EXPECT_EQ(std::count_if(w.begin(), w.end(), [](const std::string& s) { return s.find("backward can never fire") != std::string::npos; }), 1)
      << "said once, though -1.5 is past both v_clip_min and the smallest cosine";
  // Turns on the spot have their own threshold (path yaw source): only walking
  // turns cannot fire ("left turn can never fire" had been said of a preset
  // whose run labelled 19 % stop_left).
  EXPECT_TRUE(AnyContains(w, "left turn while walking can never fire"));
  EXPECT_TRUE(AnyContains(w, "right turn while walking can never fire"));
  EXPECT_TRUE(AnyContains(w, "(turns on the spot use in_place_turn_threshold_rad_s 0.4)"));
  EXPECT_FALSE(AnyContains(w, "on the spot can never fire"));
  o.in_place_turn_threshold_rad_s = 0.5;
  EXPECT_TRUE(AnyContains(o.Warnings(60), "left turn on the spot can never fire"));
  o.yaw_source = YawSource::kCamera;
  w = o.Warnings(60);
  EXPECT_TRUE(AnyContains(w, "left turn can never fire"));
  EXPECT_TRUE(AnyContains(w, "right turn can never fire"));
  // A cosine threshold beyond +-1 cannot fire even with a wide clip.
  MotionOptions c;
  c.v_clip_max = 5;
  c.forward_threshold = 1.2;
  EXPECT_TRUE(AnyContains(c.Warnings(60), "forward can never fire"));
}

TEST(MotionOptions, LoadMissingOrBrokenFileNamesIt) {
  egonav::testing::TempDir dir;
  EXPECT_THROW(LoadMotionPreset((dir / "none.json").string()), Error);
  WriteFileAtomic(dir / "bad.json", "{\"name\": ");
  try {
    LoadMotionPreset((dir / "bad.json").string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
  }
}

}  // namespace
}  // namespace egonav::motion
