// The edits a labeller makes to a session, as undoable commands. Frame ranges
// are half-open [begin, end) source-video frame indices (dataset::FrameRange).
//
//   undo.Push(std::make_unique<PaintActionCommand>(FrameRange{120, 180}, action), session);
//   undo.Push(ClearCorrections({150, 160}), session);       // back to automatic
//   undo.Push(TrimEpisode(session, 0, {30, 900}), session); // throws Error on a bad range
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/dataset/session.h"
#include "ui/commands/command.h"

namespace egonav::ui {

// A frame range as the studio writes it for people: first and last frame,
// both included ("30-39" for [30, 40)), in the history, the episode list,
// the prompts and the selection alike.
std::string FramesText(dataset::FrameRange range);

// Adds a correction giving `range` the final label `action`. Inside a group,
// consecutive paints of the same action over touching ranges fold into one
// correction (one stroke = one correction).
class PaintActionCommand : public Command {
 public:
  PaintActionCommand(dataset::FrameRange range, motion::Action action);
  void Apply(dataset::Session& session) override;
  void Revert(dataset::Session& session) override;
  std::string Describe() const override;
  bool MergeWith(Command& next, dataset::Session& session) override;

 private:
  dataset::LabelCorrection correction_;
};

// Removes every correction's coverage of `range` (splitting corrections that
// straddle it), so those frames return to their automatic labels.
std::unique_ptr<Command> ClearCorrections(dataset::FrameRange range);

// Replaces the whole episode list; the primitive behind the episode edits below.
std::unique_ptr<Command> SetEpisodes(std::vector<dataset::Episode> episodes, std::string description);

// Episode edits; `episode` indexes session.episodes. They validate against the
// session and throw Error naming the episode and the problem.
std::unique_ptr<Command> SetInstruction(const dataset::Session& session, size_t episode, std::string text);
std::unique_ptr<Command> SetPrompts(const dataset::Session& session, size_t episode,
                                    std::vector<dataset::PromptSpan> prompts);
std::unique_ptr<Command> SetTags(const dataset::Session& session, size_t episode,
                                 std::map<std::string, std::string> tags);
// Thin wrappers over core/dataset/episodes.h: new range non-empty and inside
// Session::FrameSpan(); prompts are clipped to it.
std::unique_ptr<Command> TrimEpisode(const dataset::Session& session, size_t episode, dataset::FrameRange range);
// Splits at `frame` (begin < frame < end): the second part gets a fresh id and
// the same instruction and tags; a prompt across `frame` is kept in both
// parts, clipped to each (it is said over both halves of the walk).
std::unique_ptr<Command> SplitEpisode(const dataset::Session& session, size_t episode, int64_t frame);
// Moves the episode edges at source frame `edge` to `to` (the boundary a split
// made moves for both episodes): dataset::MoveEpisodeEdge.
std::unique_ptr<Command> MoveEpisodeEdge(const dataset::Session& session, int64_t edge, int64_t to);
std::unique_ptr<Command> AddEpisode(const dataset::Session& session, dataset::FrameRange range);
std::unique_ptr<Command> RemoveEpisode(const dataset::Session& session, size_t episode);

// Sets session.motion and recomputes the automatic layer with
// dataset::RecomputeAutomaticLabels; corrections are untouched. Revert restores
// the previous options and automatic labels exactly. Within a group,
// consecutive changes (one slider drag) fold into one.
class SetMotionOptionsCommand : public Command {
 public:
  explicit SetMotionOptionsCommand(motion::MotionOptions options, std::string what_changed = "motion parameters");
  void Apply(dataset::Session& session) override;
  void Revert(dataset::Session& session) override;
  std::string Describe() const override;
  bool MergeWith(Command& next, dataset::Session& session) override;

 private:
  motion::MotionOptions after_;
  std::string what_;
  bool have_before_ = false;
  motion::MotionOptions before_;
  dataset::AutomaticLabels labels_before_;
};

// Points the session at a video that moved; labels are kept. With
// `same_recording` the file's bytes differ from those processed (remuxed or
// re-encoded, pipeline::RecordingDifferences found nothing else) and the user
// says it is the recording labelled: the session takes its fingerprint, so
// that the export accepts it.
std::unique_ptr<Command> RelocateVideo(const dataset::Session& s, std::string new_path, bool same_recording = false);

// Coverage of `range` removed from `corrections`, order kept (pure helper).
std::vector<dataset::LabelCorrection> SubtractRange(const std::vector<dataset::LabelCorrection>& corrections,
                                                    dataset::FrameRange range);

}  // namespace egonav::ui
