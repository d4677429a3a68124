// What the review panel shows: label statistics and a queue of spans a person
// should look at, found from the session alone (no video needed).
//
//   ReviewStats stats = ComputeReviewStats(session, labels);
//   for (const ReviewItem& item : FindReviewItems(session, labels, {})) jump_to(item.range.begin);
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/dataset/session.h"

namespace egonav::ui {

// The frames counted are those that export: frames inside an episode (a
// trimmed-off frame is not; a session without episodes counts all), or those
// of one episode. Labels and VO's time per status count the same frames.
struct ReviewStats {
  std::array<int64_t, motion::kNumActions> action_frames{};  // final labels, by Action::Index
  std::array<double, 5> status_seconds{};                     // by vo::FrameStatus, seconds
  int64_t corrected_frames = 0;                               // frames in episodes whose final label is manual
  int64_t session_frames = 0;                                 // all frames, in episodes or not
};

enum class ReviewKind {
  kVoFailure,            // a run of frames where VO failed
  kLabelFlicker,         // final label changes too often in a short window
  kTurnWithoutRotation,  // a turn label where the camera barely rotated
  kNoInstruction,        // an episode without its language instruction (the HDF5 and folder exports need one)
  kWeakVo,               // VO kept tracking, but on few of its matches: its motion there is doubtful
  kTimeGap,              // no frame for a while (dataset::FindTimeGaps): dropped frames or joined clips
};
const char* ToString(ReviewKind kind);

struct ReviewItem {
  ReviewKind kind;
  dataset::FrameRange range;  // source frame indices
  std::string note;           // one line for the queue ("VO failed for 0.8 s")
  std::string episode_id;     // the episode it is about (kNoInstruction), "" for spans of frames
  friend bool operator==(const ReviewItem&, const ReviewItem&) = default;
};

struct ReviewOptions {
  int64_t min_failure_frames = 3;   // shorter VO failures are not listed
  double flicker_window_s = 1.0;    // window for counting label changes, seconds
  int flicker_changes = 3;          // this many changes within the window = flicker
  // A turn run whose mean |w_raw| stays below this fraction of the turn
  // threshold is "turn without rotation".
  double turn_rotation_fraction = 0.5;
  int64_t min_turn_frames = 6;      // shorter turn runs are ignored
  // Weak VO: measured frames that track (ok, low parallax) with an inlier
  // ratio below this, one after another for at least min_weak_vo_s seconds.
  // On 5 simulated walks (hand-held and head-worn) the ratio has a median of
  // 0.45 and 5 % of frames below 0.17, but no run below 0.25 lasts 0.2 s.
  double weak_vo_inlier_ratio = 0.25;
  double min_weak_vo_s = 0.5;
};

// `labels` are the final labels aligned with session.frames (Session::FinalActions).
// `only`: the frames of one episode (its range), else every episode's.
ReviewStats ComputeReviewStats(const dataset::Session& session, const std::vector<motion::Action>& labels,
                               const std::optional<dataset::FrameRange>& only = std::nullopt);
// Items in ReviewOrder; where the session has episodes, only spans
// that reach into one (the rest does not export).
std::vector<ReviewItem> FindReviewItems(const dataset::Session& session, const std::vector<motion::Action>& labels,
                                        const ReviewOptions& options);

// The queue's order: by start frame, then kind, end, episode and note (a
// total order: N after an item that was fixed goes on strictly past it, also
// among items that start on one frame).
bool ReviewOrder(const ReviewItem& a, const ReviewItem& b);

// Which items the queue shows (the Review tab's filter): of one kind, and
// reaching into one range (the selected episode); unset: all.
struct ReviewFilter {
  std::optional<ReviewKind> kind;
  std::optional<dataset::FrameRange> within;
};
std::vector<ReviewItem> FilterReviewItems(const std::vector<ReviewItem>& items, const ReviewFilter& filter);

// Where N (`dir` +1) or P (-1) goes in `queue` (in ReviewOrder) from
// `current`, the item last chosen (nullopt: none yet: the first or the last
// item). When `current` has left the queue, as an item does once it is fixed,
// the queue goes on from where it stood: the first item after it in
// ReviewOrder, or the last before it. Wraps; `queue` must not be empty.
size_t StepReviewQueue(const std::vector<ReviewItem>& queue, const std::optional<ReviewItem>& current, int dir);

}  // namespace egonav::ui
