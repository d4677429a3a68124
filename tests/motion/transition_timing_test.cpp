// Transition timing: hand-made label sequences with known offsets per kind.
#include <gtest/gtest.h>

#include "core/motion/label_eval.h"
#include "core/motion/transition_timing.h"
#include "core/util/error.h"
#include "tests/motion/action_runs.h"

namespace egonav::motion {
namespace {
using namespace test_actions;

const TransitionTiming& Kind(const std::vector<TransitionTiming>& t, const std::string& kind) {
  for (const TransitionTiming& x : t)
    if (x.kind == kind) return x;
  throw std::runtime_error("no kind " + kind);
}

TEST(TransitionTiming, LateStartsEarlyEndsAndMissedTurnsByKind) {
  // gt:   S 10 | F 10 | FL 20 | F 10 | S 10 | R 10 | S 10
  // pred: S 13 | F 9  | FL 13 | F 20 | S 25 (never turns on the spot)
  const auto gt = Runs({{S, 10}, {F, 10}, {FL, 20}, {F, 10}, {S, 10}, {R, 10}, {S, 10}});
  const auto pred = Runs({{S, 13}, {F, 9}, {FL, 13}, {F, 20}, {S, 25}});
  const std::vector<TransitionTiming> t = TimeTransitions(pred, gt);
  ASSERT_EQ(t.size(), 6u);  // the kinds that occur, in the documented order
  EXPECT_EQ(t[0].kind, "stop_to_forward");
  EXPECT_EQ(Kind(t, "stop_to_forward").offsets_frames, std::vector<int64_t>{3});   // 10 -> 13
  EXPECT_EQ(Kind(t, "forward_to_stop").offsets_frames, std::vector<int64_t>{5});   // 50 -> 55
  EXPECT_EQ(Kind(t, "turn_start_walking").offsets_frames, std::vector<int64_t>{2});  // 20 -> 22
  EXPECT_EQ(Kind(t, "turn_end_walking").offsets_frames, std::vector<int64_t>{-5});   // 40 -> 35
  for (const char* kind : {"turn_start_in_place", "turn_end_in_place"}) {
    const TransitionTiming& in_place = Kind(t, kind);
    EXPECT_EQ(in_place.count, 1) << kind;
    EXPECT_EQ(in_place.Missed(), 1) << kind;
    EXPECT_FALSE(in_place.median_frames) << kind;
  }
  EXPECT_THROW(Kind(t, "stop_to_backward"), std::runtime_error);  // only kinds in the ground truth
}

TEST(TransitionTiming, NearestSameChangeWithinTheWindowAndItsStatistics) {
  // Ground truth stops at 40; the prediction stops at 36, starts again at 38, stops at 42.
  const auto gt = Runs({{F, 40}, {S, 40}});
  const auto pred = Runs({{F, 36}, {S, 2}, {F, 4}, {S, 38}});
  EXPECT_EQ(Kind(TimeTransitions(pred, gt), "forward_to_stop").offsets_frames, std::vector<int64_t>{2});
  // 30 frames late is inside the default window, 31 is not.
  EXPECT_EQ(Kind(TimeTransitions(Runs({{F, 70}, {S, 10}}), gt), "forward_to_stop").offsets_frames,
            std::vector<int64_t>{30});
  EXPECT_EQ(Kind(TimeTransitions(Runs({{F, 71}, {S, 9}}), gt), "forward_to_stop").Missed(), 1);
  // Median and mean over several of one kind: offsets +1, +4, -2.
  const auto gt3 = Runs({{F, 20}, {S, 20}, {F, 20}, {S, 20}, {F, 20}, {S, 20}});
  const auto pred3 = Runs({{F, 21}, {S, 20}, {F, 23}, {S, 14}, {F, 20}, {S, 22}});
  const std::vector<TransitionTiming> t3 = TimeTransitions(pred3, gt3);
  const TransitionTiming& stops = Kind(t3, "forward_to_stop");
  EXPECT_EQ(stops.offsets_frames, (std::vector<int64_t>{1, 4, -2}));
  EXPECT_DOUBLE_EQ(*stops.median_frames, 1.0);
  EXPECT_DOUBLE_EQ(*stops.mean_frames, 1.0);
}

TEST(TransitionTiming, DirectionMattersAndAReversalCountsAsAStart) {
  // The truth turns left on the spot, then right; the prediction turns right only.
  const auto gt = Runs({{S, 10}, {L, 10}, {R, 10}, {S, 10}});
  const auto pred = Runs({{S, 20}, {R, 10}, {S, 10}});
  const std::vector<TransitionTiming> t = TimeTransitions(pred, gt);
  const TransitionTiming& starts = Kind(t, "turn_start_in_place");
  EXPECT_EQ(starts.count, 2);  // S -> L at 10 and L -> R at 20
  // Left at 10: the prediction never turns left (S -> R is another change); L -> R at 20 is not S -> R either.
  EXPECT_EQ(starts.Missed(), 2);
  EXPECT_EQ(Kind(t, "turn_end_in_place").offsets_frames, std::vector<int64_t>{0});
}

TEST(TransitionTiming, BackwardStepsAndBadInput) {
  const auto gt = Runs({{S, 10}, {B, 10}, {S, 10}});
  const auto t = TimeTransitions(Runs({{S, 12}, {B, 10}, {S, 8}}), gt);
  EXPECT_EQ(Kind(t, "stop_to_backward").offsets_frames, std::vector<int64_t>{2});
  EXPECT_EQ(Kind(t, "backward_to_stop").offsets_frames, std::vector<int64_t>{2});
  EXPECT_THROW(TimeTransitions(Runs({{S, 29}}), gt), Error);
  EXPECT_THROW(TimeTransitions(gt, gt, -1), Error);
}

TEST(TransitionTiming, LabelEvaluationCarriesItInItsJson) {
  const auto gt = Runs({{S, 10}, {F, 20}, {S, 10}});
  const auto pred = Runs({{S, 13}, {F, 20}, {S, 7}});
  const LabelEvaluation e = EvaluateLabels(pred, gt);
  ASSERT_EQ(e.transitions.size(), 2u);
  const nlohmann::json j = ToJson(e)["detail"]["transitions"];
  EXPECT_EQ(j["stop_to_forward"]["offsets_frames"], nlohmann::json::array({3}));
  EXPECT_EQ(j["forward_to_stop"]["count"], 1);
  EXPECT_EQ(j["forward_to_stop"]["found"], 1);
  EXPECT_EQ(j["forward_to_stop"]["missed"], 0);
  EXPECT_DOUBLE_EQ(j["forward_to_stop"]["median_frames"].get<double>(), 3.0);
}

}  // namespace
}  // namespace egonav::motion
