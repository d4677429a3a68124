#include "ui/commands/session_commands.h"

#include <algorithm>
#include <filesystem>

#include "core/dataset/episodes.h"
#include "core/util/error.h"
#include "core/video/frame_source.h"

namespace egonav::ui {

std::string FramesText(dataset::FrameRange r) {
  return std::to_string(r.begin) + "-" + std::to_string(r.end - 1);
}

namespace {

// An edit's range in an error: half-open, which an empty range can be.
std::string RangeText(dataset::FrameRange r) {
  return "[" + std::to_string(r.begin) + ", " + std::to_string(r.end) + ")";
}

// Snapshot-based command: stores the state before Apply and puts it back.
template <typename T, typename Get>
class SnapshotCommand : public Command {
 public:
  SnapshotCommand(Get get, T after, std::string description)
      : get_(get), after_(std::move(after)), description_(std::move(description)) {}
  void Apply(dataset::Session& s) override {
    before_ = get_(s);
    get_(s) = after_;
  }
  void Revert(dataset::Session& s) override { get_(s) = before_; }
  std::string Describe() const override { return description_; }

 private:
  Get get_;
  T after_, before_;
  std::string description_;
};

template <typename T, typename Get>
std::unique_ptr<Command> MakeSnapshot(Get get, T after, std::string description) {
  return std::make_unique<SnapshotCommand<T, Get>>(get, std::move(after), std::move(description));
}

const dataset::Episode& EpisodeAt(const dataset::Session& s, size_t i) {
  if (i >= s.episodes.size())
    throw Error("episode", "#" + std::to_string(i),
                "does not exist (session has " + std::to_string(s.episodes.size()) + " episodes)");
  return s.episodes[i];
}

}  // namespace

std::vector<dataset::LabelCorrection> SubtractRange(const std::vector<dataset::LabelCorrection>& corrections,
                                                    dataset::FrameRange range) {
  std::vector<dataset::LabelCorrection> out;
  out.reserve(corrections.size() + 1);
  for (const auto& c : corrections) {
    if (c.range.end <= range.begin || c.range.begin >= range.end) {
      out.push_back(c);
      continue;
    }
    if (c.range.begin < range.begin) out.push_back({{c.range.begin, range.begin}, c.action});
    if (c.range.end > range.end) out.push_back({{range.end, c.range.end}, c.action});
  }
  return out;
}

PaintActionCommand::PaintActionCommand(dataset::FrameRange range, motion::Action action)
    : correction_{range, action} {
  if (range.size() <= 0) throw Error("paint", RangeText(range), "empty frame range");
}

void PaintActionCommand::Apply(dataset::Session& s) { s.corrections.push_back(correction_); }

void PaintActionCommand::Revert(dataset::Session& s) {
  if (!s.corrections.empty() && s.corrections.back() == correction_) s.corrections.pop_back();
}

std::string PaintActionCommand::Describe() const {
  return "paint " + motion::ToString(correction_.action) + " " + FramesText(correction_.range);
}

bool PaintActionCommand::MergeWith(Command& next_command, dataset::Session& s) {
  auto* next = dynamic_cast<PaintActionCommand*>(&next_command);
  if (!next || !(next->correction_.action == correction_.action)) return false;
  if (s.corrections.empty() || !(s.corrections.back() == correction_)) return false;
  const dataset::FrameRange a = correction_.range, b = next->correction_.range;
  if (b.begin > a.end || b.end < a.begin) return false;  // not touching: a separate correction
  correction_.range = {std::min(a.begin, b.begin), std::max(a.end, b.end)};
  s.corrections.back() = correction_;
  return true;
}

std::unique_ptr<Command> ClearCorrections(dataset::FrameRange range) {
  // The "after" depends on the corrections at apply time, so this one computes it then.
  class Clear : public Command {
   public:
    explicit Clear(dataset::FrameRange r) : range_(r) {}
    void Apply(dataset::Session& s) override {
      before_ = s.corrections;
      s.corrections = SubtractRange(s.corrections, range_);
    }
    void Revert(dataset::Session& s) override { s.corrections = before_; }
    std::string Describe() const override { return "clear corrections " + FramesText(range_); }

   private:
    dataset::FrameRange range_;
    std::vector<dataset::LabelCorrection> before_;
  };
  if (range.size() <= 0) throw Error("clear", RangeText(range), "empty frame range");
  return std::make_unique<Clear>(range);
}

std::unique_ptr<Command> SetEpisodes(std::vector<dataset::Episode> episodes, std::string description) {
  auto get = [](dataset::Session& s) -> std::vector<dataset::Episode>& { return s.episodes; };
  return MakeSnapshot(get, std::move(episodes), std::move(description));
}

std::unique_ptr<Command> SetInstruction(const dataset::Session& s, size_t i, std::string text) {
  auto episodes = s.episodes;
  EpisodeAt(s, i);
  episodes[i].instruction = std::move(text);
  return SetEpisodes(std::move(episodes), "set instruction of " + s.episodes[i].id);
}

std::unique_ptr<Command> SetPrompts(const dataset::Session& s, size_t i, std::vector<dataset::PromptSpan> prompts) {
  const auto& ep = EpisodeAt(s, i);
  auto episodes = s.episodes;
  episodes[i].prompts = std::move(prompts);
  dataset::CheckEpisodes(s, episodes);
  return SetEpisodes(std::move(episodes), "set prompts of " + ep.id);
}

std::unique_ptr<Command> SetTags(const dataset::Session& s, size_t i, std::map<std::string, std::string> tags) {
  EpisodeAt(s, i);
  auto episodes = s.episodes;
  episodes[i].tags = std::move(tags);
  return SetEpisodes(std::move(episodes), "set tags of " + s.episodes[i].id);
}

std::unique_ptr<Command> TrimEpisode(const dataset::Session& s, size_t i, dataset::FrameRange range) {
  const auto& ep = EpisodeAt(s, i);
  return SetEpisodes(dataset::TrimEpisode(s, ep.id, range), "trim " + ep.id + " to " + FramesText(range));
}

std::unique_ptr<Command> SplitEpisode(const dataset::Session& s, size_t i, int64_t frame) {
  const auto& ep = EpisodeAt(s, i);
  return SetEpisodes(dataset::SplitEpisode(s, ep.id, frame), "split " + ep.id + " at " + std::to_string(frame));
}

std::unique_ptr<Command> MoveEpisodeEdge(const dataset::Session& s, int64_t edge, int64_t to) {
  return SetEpisodes(dataset::MoveEpisodeEdge(s, edge, to), "move " + dataset::EpisodeIdsAtEdge(s, edge) + " edge " +
                                                                std::to_string(edge) + " to " + std::to_string(to));
}

std::unique_ptr<Command> AddEpisode(const dataset::Session& s, dataset::FrameRange range) {
  dataset::Episode ep;
  ep.range = range;
  auto episodes = dataset::AddEpisode(s, ep);
  return SetEpisodes(episodes, "add episode " + episodes.back().id);
}

std::unique_ptr<Command> RemoveEpisode(const dataset::Session& s, size_t i) {
  const auto& ep = EpisodeAt(s, i);
  return SetEpisodes(dataset::RemoveEpisode(s, ep.id), "remove episode " + ep.id);
}

SetMotionOptionsCommand::SetMotionOptionsCommand(motion::MotionOptions options, std::string what_changed)
    : after_(std::move(options)), what_(std::move(what_changed)) {
  after_.Check();
}

void SetMotionOptionsCommand::Apply(dataset::Session& s) {
  before_ = s.motion;
  labels_before_ = dataset::SaveAutomaticLabels(s);
  have_before_ = true;
  s.motion = after_;
  dataset::RecomputeAutomaticLabels(s);
}

void SetMotionOptionsCommand::Revert(dataset::Session& s) {
  if (!have_before_) return;
  s.motion = before_;
  dataset::RestoreAutomaticLabels(s, labels_before_);
}

std::string SetMotionOptionsCommand::Describe() const { return "change " + what_; }

bool SetMotionOptionsCommand::MergeWith(Command& next_command, dataset::Session& s) {
  auto* next = dynamic_cast<SetMotionOptionsCommand*>(&next_command);
  if (!next || !have_before_) return false;
  after_ = next->after_;
  s.motion = after_;
  dataset::RecomputeAutomaticLabels(s);
  return true;
}

std::unique_ptr<Command> RelocateVideo(const dataset::Session& s, std::string new_path, bool same_recording) {
  dataset::SourceVideo after = s.source;
  // Absolute, as processing records it: a session saved with "walk.mp4" had
  // lost its video when opened from another folder.
  after.path = std::filesystem::absolute(new_path).lexically_normal().string();
  if (same_recording && !after.fingerprint.empty()) after.fingerprint = video::FileFingerprint(after.path);
  auto get = [](dataset::Session& session) -> dataset::SourceVideo& { return session.source; };
  return MakeSnapshot(get, std::move(after), same_recording ? "relocate video (same recording)" : "relocate video");
}

}  // namespace egonav::ui
