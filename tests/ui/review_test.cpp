// Review statistics and queue on a synthetic session with known trouble spots.
#include <algorithm>
#include <limits>

#include <gtest/gtest.h>

#include "tests/ui/session_fixture.h"
#include "ui/model/review.h"

namespace egonav::ui {
namespace {

TEST(Review, HistogramAndStatusTimesMatchTheSyntheticWalk) {
  dataset::Session s = testing::MakeSession();
  const auto labels = s.FinalActions();
  ReviewStats st = ComputeReviewStats(s, labels);
  int64_t total = 0;
  for (auto n : st.action_frames) total += n;
  EXPECT_EQ(total, 600);
  EXPECT_GT(st.action_frames[testing::kForwardLeft.Index()], 60);
  EXPECT_NEAR(st.status_seconds[static_cast<int>(vo::FrameStatus::kStationary)], 120 / 60.0, 0.05);
  EXPECT_EQ(st.corrected_frames, 0);
  EXPECT_EQ(st.session_frames, 600);
}

// Trimmed-off frames are not exported, so the figures leave them out: the
// labels and VO's time per status alike (the status had covered the whole
// video, beside labels of the episodes only).
TEST(Review, StatsCountOnlyTheFramesOfEpisodes) {
  dataset::Session s = testing::MakeSession();
  EXPECT_NEAR(ComputeReviewStats(s, s.FinalActions()).status_seconds[3], 120 / 60.0, 0.05);
  s.episodes[0].range = {100, 500};
  s.corrections.push_back({{50, 150}, testing::kStop});
  const ReviewStats st = ComputeReviewStats(s, s.FinalActions());
  int64_t total = 0;
  for (auto n : st.action_frames) total += n;
  EXPECT_EQ(total, 400);
  EXPECT_EQ(st.session_frames, 600);
  EXPECT_EQ(st.corrected_frames, 50) << "only the corrected frames inside the episode";
  EXPECT_NEAR(st.status_seconds[3], 20 / 60.0, 1e-9) << "stationary from 480: 20 frames of the episode";
  double seconds = 0;
  for (double t : st.status_seconds) seconds += t;
  EXPECT_NEAR(seconds, 400 / 60.0, 1e-9);

  // One episode's own figures, for the Review tab's "episode" choice.
  s.episodes.push_back(s.episodes[0]);
  s.episodes[1].id = "ep001";
  s.episodes[1].range = {500, 600};
  const ReviewStats second = ComputeReviewStats(s, s.FinalActions(), s.episodes[1].range);
  EXPECT_EQ(second.action_frames[testing::kStop.Index()], 100);
  EXPECT_EQ(second.corrected_frames, 0);
  EXPECT_NEAR(second.status_seconds[3], 100 / 60.0, 1e-9);
}

// A stall while recording: the two frames either side of it, so that N
// lands where the picture jumps.
TEST(Review, QueueFindsAJumpInTheFrameTimes) {
  dataset::Session s = testing::MakeSession();
  auto gaps = [&] {
    std::vector<ReviewItem> found;
    for (const ReviewItem& item : FindReviewItems(s, s.FinalActions(), {}))
      if (item.kind == ReviewKind::kTimeGap) found.push_back(item);
    return found;
  };
  EXPECT_TRUE(gaps().empty());
  for (size_t k = 300; k < s.frames.size(); ++k) s.frames[k].t_s += 0.5;
  const std::vector<ReviewItem> found = gaps();
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].range, (dataset::FrameRange{299, 301}));
  EXPECT_EQ(found[0].note, "a step of 0.52 s between frames: frames dropped or clips joined");
  EXPECT_STREQ(ToString(ReviewKind::kTimeGap), "time_gap");
}

TEST(Review, QueueFindsVoFailureFlickerAndTurnWithoutRotation) {
  dataset::Session s = testing::MakeSession();
  for (int k = 100; k < 112; ++k) s.frames[k].vo.status = vo::FrameStatus::kFailed;
  // Flicker painted by hand: alternate every 5 frames over 40 frames.
  for (int64_t f = 400; f < 440; f += 10) s.corrections.push_back({{f, f + 5}, testing::kStop});
  // A turn label over frames where the camera goes straight.
  s.corrections.push_back({{20, 60}, testing::kForwardLeft});
  const auto items = FindReviewItems(s, s.FinalActions(), {});
  auto has = [&](ReviewKind kind, int64_t inside) {
    for (const auto& it : items)
      if (it.kind == kind && it.range.Contains(inside)) return true;
    return false;
  };
  EXPECT_TRUE(has(ReviewKind::kVoFailure, 105));
  EXPECT_TRUE(has(ReviewKind::kLabelFlicker, 420));
  EXPECT_TRUE(has(ReviewKind::kTurnWithoutRotation, 40));
  EXPECT_FALSE(has(ReviewKind::kTurnWithoutRotation, 260));  // the real turn rotates
  EXPECT_FALSE(has(ReviewKind::kNoInstruction, 0)) << "the episode has its instruction";
  EXPECT_FALSE(has(ReviewKind::kWeakVo, 0)) << "the fixture's VO keeps 83 % of its matches";
  for (size_t i = 1; i < items.size(); ++i) EXPECT_LE(items[i - 1].range.begin, items[i].range.begin);
}

// Each item spans what is wrong, no more: painting over a flicker item with
// one action must not relabel the correct frames around it.
TEST(Review, ItemsSpanExactlyTheirFrames) {
  dataset::Session s = testing::MakeSession();  // 60 fps, walking straight at 400
  for (int k = 100; k < 112; ++k) s.frames[k].vo.status = vo::FrameStatus::kFailed;
  s.corrections.push_back({{360, 400}, testing::kForwardLeft});  // an ordinary change at 360, 0.67 s before
  for (int64_t f = 400; f < 440; f += 10) s.corrections.push_back({{f, f + 5}, testing::kStop});
  // A turn on the spot at 0.17 rad/s: above half the walking threshold (0.15),
  // below half the in-place one (0.20), which is what labels it.
  s.corrections.push_back({{500, 540}, motion::Action{motion::Linear::kStop, motion::Angular::kLeft}});
  for (int64_t k = 500; k < 540; ++k) s.frames[k].signals.w_raw = 0.17;
  const auto items = FindReviewItems(s, s.FinalActions(), {});
  const auto find = [&](ReviewKind kind, int64_t inside) -> const ReviewItem* {
    for (const auto& it : items)
      if (it.kind == kind && it.range.Contains(inside)) return &it;
    return nullptr;
  };
  const ReviewItem* failure = find(ReviewKind::kVoFailure, 105);
  ASSERT_TRUE(failure);
  EXPECT_EQ(failure->range, (dataset::FrameRange{100, 112}));
  EXPECT_EQ(failure->note, "VO failed for 0.20 s") << "12 frames at 60 fps (it had said 0.18)";
  const ReviewItem* flicker = find(ReviewKind::kLabelFlicker, 420);
  ASSERT_TRUE(flicker);
  EXPECT_EQ(flicker->range, (dataset::FrameRange{400, 435})) << "it had begun at 359, before the change at 360";
  EXPECT_EQ(flicker->note, "8 label changes in 0.58 s");
  const ReviewItem* spot = find(ReviewKind::kTurnWithoutRotation, 520);
  ASSERT_TRUE(spot) << "a turn on the spot is judged by the in-place threshold";
  EXPECT_EQ(spot->range, (dataset::FrameRange{500, 540}));
  EXPECT_EQ(spot->note, "turn label, mean |w| 0.17 rad/s (threshold 0.40)");
}

// VO that tracks on a fifth of its matches for 0.5 s or more is queued, over
// the frames it lasts; interpolated frames in between do not end it.
TEST(Review, QueueFindsSustainedWeakVo) {
  dataset::Session s = testing::MakeSession();  // 60 fps
  auto weaken = [&](int64_t begin, int64_t end) {
    for (int64_t k = begin; k < end; ++k) {
      s.frames[k].vo.inlier_ratio = 0.2;
      s.frames[k].vo.measured = k % 2 == 0;  // stride 2, as at 60 fps
    }
  };
  weaken(300, 342);  // 0.70 s, measured on 300, 302, ..., 340; 342 is the next good measurement
  weaken(500, 520);  // 0.33 s: a brief dip, not listed
  s.frames[700].vo.inlier_ratio = std::numeric_limits<double>::quiet_NaN();  // no ratio: not weak
  const auto items = FindReviewItems(s, s.FinalActions(), {});
  std::vector<ReviewItem> weak;
  for (const ReviewItem& item : items)
    if (item.kind == ReviewKind::kWeakVo) weak.push_back(item);
  ASSERT_EQ(weak.size(), 1u);
  EXPECT_EQ(weak[0].range, (dataset::FrameRange{300, 342}));
  EXPECT_EQ(weak[0].note, "VO on 20 % inliers for 0.70 s");
}

// An episode without an instruction is queued before the ALOHA export
// refuses it, over the episode's frames.
TEST(Review, QueueFindsEpisodesWithoutInstruction) {
  dataset::Session s = testing::MakeSession();
  s.episodes[0].instruction.clear();
  const auto items = FindReviewItems(s, s.FinalActions(), {});
  auto it = std::find_if(items.begin(), items.end(),
                         [](const ReviewItem& i) { return i.kind == ReviewKind::kNoInstruction; });
  ASSERT_NE(it, items.end());
  EXPECT_EQ(it->range, s.episodes[0].range);
  EXPECT_NE(it->note.find(s.episodes[0].id), std::string::npos) << it->note;
}

// Spans that no episode reaches into do not export (trimmed off, between
// episodes): not listed. Without episodes every span is.
TEST(Review, QueueLeavesOutSpansOutsideEveryEpisode) {
  dataset::Session s = testing::MakeSession();
  for (int k = 100; k < 112; ++k) s.frames[k].vo.status = vo::FrameStatus::kFailed;
  for (int k = 500; k < 512; ++k) s.frames[k].vo.status = vo::FrameStatus::kFailed;
  auto failures_at = [&] {
    std::vector<int64_t> begins;
    for (const ReviewItem& item : FindReviewItems(s, s.FinalActions(), {}))
      if (item.kind == ReviewKind::kVoFailure) begins.push_back(item.range.begin);
    return begins;
  };
  EXPECT_EQ(failures_at(), (std::vector<int64_t>{100, 500}));
  s.episodes[0].range = {0, 300};
  EXPECT_EQ(failures_at(), (std::vector<int64_t>{100})) << "500 is trimmed off";
  s.episodes[0].range = {105, 300};
  EXPECT_EQ(failures_at(), (std::vector<int64_t>{100})) << "a span reaching into the episode stays";
  s.episodes.clear();
  EXPECT_EQ(failures_at(), (std::vector<int64_t>{100, 500})) << "no episodes: every span";
}

// N and P step through the queue from the item last chosen; once that item
// has left the queue (fixed), they go on from where it stood instead of
// from its old position, which now names the item after it.
TEST(Review, StepGoesOnFromAnItemThatWasFixed) {
  auto item = [](int64_t begin) { return ReviewItem{ReviewKind::kLabelFlicker, {begin, begin + 30}, "", ""}; };
  const std::vector<ReviewItem> queue = {item(100), item(300), item(500)};
  EXPECT_EQ(StepReviewQueue(queue, std::nullopt, +1), 0u);
  EXPECT_EQ(StepReviewQueue(queue, std::nullopt, -1), 2u);
  EXPECT_EQ(StepReviewQueue(queue, item(300), +1), 2u);
  EXPECT_EQ(StepReviewQueue(queue, item(300), -1), 0u);
  EXPECT_EQ(StepReviewQueue(queue, item(500), +1), 0u) << "wraps";
  const std::vector<ReviewItem> fixed = {item(100), item(500)};  // 300 was relabelled
  EXPECT_EQ(StepReviewQueue(fixed, item(300), +1), 1u) << "500, the item after the one fixed";
  EXPECT_EQ(StepReviewQueue(fixed, item(300), -1), 0u);
  EXPECT_EQ(StepReviewQueue({item(100)}, item(300), +1), 0u) << "none after it: wraps to the first";
  EXPECT_EQ(StepReviewQueue({item(500)}, item(300), -1), 0u) << "none before it: wraps to the last";
  // Items that start on one frame: after the one fixed comes the next in
  // the queue's order, not one before it (sorting by frame alone had let N
  // go back to an item already seen).
  ReviewItem failure = item(300), weak = item(300);
  failure.kind = ReviewKind::kVoFailure;
  weak.kind = ReviewKind::kWeakVo;
  std::vector<ReviewItem> same_frame = {item(300), failure, weak, item(500)};
  std::sort(same_frame.begin(), same_frame.end(), ReviewOrder);
  ASSERT_EQ(same_frame[0], failure);  // kinds in their enum's order
  const std::vector<ReviewItem> failure_fixed = {same_frame[1], same_frame[2], same_frame[3]};
  EXPECT_EQ(failure_fixed[StepReviewQueue(failure_fixed, failure, +1)], same_frame[1]);
  EXPECT_EQ(failure_fixed[StepReviewQueue(failure_fixed, failure, -1)], item(500)) << "none before it: wraps";
  const std::vector<ReviewItem> flicker_fixed = {failure, weak, item(500)};
  EXPECT_EQ(flicker_fixed[StepReviewQueue(flicker_fixed, item(300), +1)], weak)
      << "past the failure at the same frame, seen before it";
}

// The Review tab's filter: one kind, and items reaching into one range.
TEST(Review, FilterKeepsOneKindAndOneEpisodesItems) {
  auto item = [](ReviewKind kind, int64_t begin) { return ReviewItem{kind, {begin, begin + 30}, "", ""}; };
  const std::vector<ReviewItem> items = {item(ReviewKind::kVoFailure, 100), item(ReviewKind::kLabelFlicker, 280),
                                         item(ReviewKind::kVoFailure, 500)};
  EXPECT_EQ(FilterReviewItems(items, {}), items);
  EXPECT_EQ(FilterReviewItems(items, {ReviewKind::kVoFailure, std::nullopt}),
            (std::vector<ReviewItem>{items[0], items[2]}));
  EXPECT_EQ(FilterReviewItems(items, {std::nullopt, dataset::FrameRange{300, 600}}),
            (std::vector<ReviewItem>{items[1], items[2]}))
      << "the flicker from 280 reaches into it";
  EXPECT_TRUE(FilterReviewItems(items, {ReviewKind::kWeakVo, std::nullopt}).empty());
}

}  // namespace
}  // namespace egonav::ui
