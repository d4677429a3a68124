#include <gtest/gtest.h>

#include "core/motion/label_eval.h"
#include "core/util/error.h"
#include "tests/motion/action_runs.h"

namespace egonav::motion {
namespace {
using namespace test_actions;

TEST(LabelEval, PerfectPredictionScoresOne) {
  auto gt = Runs({{S, 10}, {F, 20}, {L, 10}});
  LabelEvaluation e = EvaluateLabels(gt, gt);
  EXPECT_DOUBLE_EQ(e.accuracy, 1.0);
  EXPECT_DOUBLE_EQ(e.segment_f1, 1.0);
  EXPECT_EQ(e.turn_onsets, 1);
  EXPECT_EQ(e.onset_latencies_frames, std::vector<int64_t>{0});
  EXPECT_EQ(e.confusion[F.Index()][F.Index()], 20);
  EXPECT_EQ(e.sign_flips, 0);
}

TEST(LabelEval, HandComputedSequence) {
  // frame:   0-9   10-29   30-39   40-49   50-59
  // gt:      S     F       L       S       B
  // pred:    S     F(12-29; 10,11 S)  L(35-39; 30-34 S)  S   F (50-54) B (55-59)
  auto gt = Runs({{S, 10}, {F, 20}, {L, 10}, {S, 10}, {B, 10}});
  auto pred = Runs({{S, 12}, {F, 18}, {S, 5}, {L, 5}, {S, 10}, {F, 5}, {B, 5}});
  LabelEvaluation e = EvaluateLabels(pred, gt);
  // Wrong frames: 10, 11 (S for F), 30-34 (S for L), 50-54 (F for B): 12 of 60.
  EXPECT_DOUBLE_EQ(e.accuracy, 48.0 / 60.0);
  EXPECT_EQ(e.confusion[F.Index()][S.Index()], 2);
  EXPECT_EQ(e.confusion[L.Index()][S.Index()], 5);
  EXPECT_EQ(e.confusion[B.Index()][F.Index()], 5);
  EXPECT_EQ(e.confusion[B.Index()][B.Index()], 5);
  EXPECT_EQ(e.confusion[S.Index()][S.Index()], 20);
  // Segments: gt 5, pred 7. Matches: S[0,10) vs S[0,12) IoU 10/12; F[10,30) vs
  // F[12,30) 18/20; L[30,40) vs L[35,40) 5/10 = 0.5 (counts); S[40,50) exact;
  // B[50,60) vs B[55,60) 0.5 (counts). 5 matched: F1 = 2*5/(5+7) = 10/12.
  EXPECT_EQ(e.gt_segments, 5);
  EXPECT_EQ(e.predicted_segments, 7);
  EXPECT_EQ(e.matched_segments, 5);
  EXPECT_DOUBLE_EQ(e.segment_precision, 5.0 / 7.0);
  EXPECT_DOUBLE_EQ(e.segment_recall, 1.0);
  EXPECT_DOUBLE_EQ(e.segment_f1, 10.0 / 12.0);
  // One left onset at 30, predicted at 35.
  EXPECT_EQ(e.turn_onsets, 1);
  EXPECT_EQ(e.onset_latencies_frames, std::vector<int64_t>{5});
  EXPECT_DOUBLE_EQ(*e.onset_latency_median_frames, 5.0);
  // Frames 50-54: gt backward, predicted forward.
  EXPECT_EQ(e.sign_flips, 5);
}

TEST(LabelEval, SegmentBelowHalfIouDoesNotMatch) {
  auto gt = Runs({{S, 10}, {L, 10}});
  auto pred = Runs({{S, 16}, {L, 4}});  // L IoU 4/10
  LabelEvaluation e = EvaluateLabels(pred, gt);
  EXPECT_EQ(e.matched_segments, 1);  // S: 10/16
  EXPECT_DOUBLE_EQ(e.segment_f1, 2.0 / 4.0);
}

// At a low IoU threshold one long predicted segment overlaps several gt ones
// of its action: it matches one of them (precision had gone above 1).
TEST(LabelEval, APredictedSegmentMatchesOneGroundTruthSegment) {
  auto gt = Runs({{F, 14}, {S, 1}, {F, 12}, {S, 1}, {F, 13}});
  auto pred = Runs({{F, 41}});
  LabelEvaluation e = EvaluateLabels(pred, gt, {.segment_iou = 0.1});
  EXPECT_EQ(e.matched_segments, 1);
  EXPECT_DOUBLE_EQ(e.segment_precision, 1.0);
  EXPECT_DOUBLE_EQ(e.segment_recall, 1.0 / 5.0);
  EXPECT_DOUBLE_EQ(e.segment_f1, 2.0 / 6.0);
}

TEST(LabelEval, OnsetLatencyEarlyLateMissedAndWrongDirection) {
  // Onsets: L at 100 (pred L from 90: -10), R at 200 (pred L only: missed),
  // forward_left at 300 (pred FL from 340: 40), R at 500 (pred R at 570: beyond +60, missed).
  std::vector<Action> gt(700, S), pred(700, S);
  for (int k = 100; k < 150; ++k) gt[k] = L;
  for (int k = 90; k < 150; ++k) pred[k] = L;
  for (int k = 200; k < 250; ++k) gt[k] = R;
  for (int k = 200; k < 250; ++k) pred[k] = L;
  for (int k = 300; k < 400; ++k) gt[k] = FL;
  for (int k = 340; k < 400; ++k) pred[k] = FL;
  for (int k = 500; k < 600; ++k) gt[k] = R;
  for (int k = 570; k < 600; ++k) pred[k] = R;
  LabelEvaluation e = EvaluateLabels(pred, gt);
  EXPECT_EQ(e.turn_onsets, 4);
  EXPECT_EQ(e.missed_turn_onsets, 2);
  EXPECT_EQ(e.onset_latencies_frames, (std::vector<int64_t>{-10, 40}));
  EXPECT_DOUBLE_EQ(*e.onset_latency_mean_frames, 15.0);
  EXPECT_DOUBLE_EQ(*e.onset_latency_median_frames, 15.0);
  EXPECT_EQ(*e.onset_latency_max_frames, 40);
}

TEST(LabelEval, JsonHasTheAgreedKeys) {
  auto gt = Runs({{S, 10}, {R, 10}});
  auto pred = Runs({{S, 12}, {R, 8}});
  nlohmann::json j = ToJson(EvaluateLabels(pred, gt));
  EXPECT_DOUBLE_EQ(j.at("accuracy").get<double>(), 0.9);
  EXPECT_EQ(j.at("confusion").size(), 9u);
  EXPECT_EQ(j.at("confusion")[R.Index()][S.Index()], 2);
  EXPECT_DOUBLE_EQ(j.at("segment_f1").get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j.at("turn_onset_latency_frames").get<double>(), 2.0);
  EXPECT_EQ(j.at("detail").at("turn_onsets").at("missed"), 0);
  EXPECT_EQ(j.at("detail").at("action_names")[0], "forward_left");
  // No detected onset: median is null.
  EXPECT_TRUE(ToJson(EvaluateLabels(Runs({{S, 5}}), Runs({{S, 5}}))).at("turn_onset_latency_frames").is_null());
}

TEST(LabelEval, MismatchedOrEmptyInputIsAnError) {
  EXPECT_THROW(EvaluateLabels(Runs({{S, 5}}), Runs({{S, 6}})), Error);
  EXPECT_THROW(EvaluateLabels({}, {}), Error);
}

}  // namespace
}  // namespace egonav::motion
