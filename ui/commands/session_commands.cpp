#include "ui/commands/session_commands.h"

#include <algorithm>
#include <filesystem>

#include "core/dataset/episodes.h"
#include "core/util/error.h"
#include "core/util/text.h"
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

// A user's text in a history entry: quoted, cut after `max_chars` bytes (at a
// UTF-8 character boundary).
std::string Quoted(const std::string& text, size_t max_chars = 40) {
  if (text.size() <= max_chars) return "\"" + text + "\"";
  size_t cut = max_chars;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return "\"" + text.substr(0, cut) + "...\"";
}

// What an edit of an episode's prompts did, for the history: "add prompt
// "..." 120-300", "remove prompt ...", "change prompt ..." (one prompt), else
// "set prompts".
std::string PromptEditText(const std::vector<dataset::PromptSpan>& before, const std::vector<dataset::PromptSpan>& after) {
  auto missing_from = [](const std::vector<dataset::PromptSpan>& from, const std::vector<dataset::PromptSpan>& in) {
    std::vector<const dataset::PromptSpan*> out;
    for (const auto& p : from)
      if (std::find(in.begin(), in.end(), p) == in.end()) out.push_back(&p);
    return out;
  };
  const auto removed = missing_from(before, after), added = missing_from(after, before);
  auto text = [](const dataset::PromptSpan& p) { return Quoted(p.text) + " " + FramesText(p.range); };
  if (removed.empty() && added.size() == 1) return "add prompt " + text(*added[0]);
  if (added.empty() && removed.size() == 1) return "remove prompt " + text(*removed[0]);
  if (added.size() == 1 && removed.size() == 1) return "change prompt to " + text(*added[0]);
  return "set prompts";
}

// "set tag fruit = red apple", "remove tag fruit", else "set tags".
std::string TagEditText(const std::map<std::string, std::string>& before, const std::map<std::string, std::string>& after) {
  std::vector<std::string> set, removed;
  for (const auto& [k, v] : after)
    if (auto it = before.find(k); it == before.end() || it->second != v) set.push_back(k + " = " + v);
  for (const auto& [k, v] : before)
    if (!after.count(k)) removed.push_back(k);
  if (set.size() == 1 && removed.empty()) return "set tag " + set[0];
  if (removed.size() == 1 && set.empty()) return "remove tag " + removed[0];
  return "set tags";
}

// ", drops 2 prompts": prompts a trim or an edge move left wholly outside
// their episode, which go with the frames (said in the history, which had
// been silent about them).
std::string DroppedPromptsText(const dataset::Session& s, const std::vector<dataset::Episode>& after) {
  size_t before_count = 0, after_count = 0;
  for (const auto& e : s.episodes) before_count += e.prompts.size();
  for (const auto& e : after) after_count += e.prompts.size();
  if (after_count >= before_count) return "";
  return " (drops " + CountOf(static_cast<int64_t>(before_count - after_count), "prompt") + ")";
}

// "kalman_q 0.004 -> 0.02": the fields an edit changed, with their values
// (the history had said only "change kalman q"); empty past three fields.
std::string ChangedFields(const motion::MotionOptions& before, const motion::MotionOptions& after) {
  const nlohmann::json a = motion::ToJson(before), b = motion::ToJson(after);
  std::string text;
  int changed = 0;
  for (const auto& [field, value] : b.items()) {
    if (field == "name" || field == "notes" || (a.contains(field) && a[field] == value)) continue;
    if (++changed > 3) return "";
    text += (text.empty() ? "" : ", ") + field + " " + (a.contains(field) ? a[field].dump() : "-") + " -> " + value.dump();
  }
  return text;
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
  const std::string description = "set instruction of " + s.episodes[i].id + " to " + Quoted(text);
  episodes[i].instruction = std::move(text);
  return SetEpisodes(std::move(episodes), description);
}

std::unique_ptr<Command> SetPrompts(const dataset::Session& s, size_t i, std::vector<dataset::PromptSpan> prompts) {
  const auto& ep = EpisodeAt(s, i);
  const std::string description = PromptEditText(ep.prompts, prompts) + " of " + ep.id;
  auto episodes = s.episodes;
  episodes[i].prompts = std::move(prompts);
  dataset::CheckEpisodes(s, episodes);
  return SetEpisodes(std::move(episodes), description);
}

std::unique_ptr<Command> SetTags(const dataset::Session& s, size_t i, std::map<std::string, std::string> tags) {
  const auto& ep = EpisodeAt(s, i);
  const std::string description = TagEditText(ep.tags, tags) + " of " + ep.id;
  auto episodes = s.episodes;
  episodes[i].tags = std::move(tags);
  return SetEpisodes(std::move(episodes), description);
}

std::unique_ptr<Command> TrimEpisode(const dataset::Session& s, size_t i, dataset::FrameRange range) {
  const auto& ep = EpisodeAt(s, i);
  auto episodes = dataset::TrimEpisode(s, ep.id, range);
  const std::string description = "trim " + ep.id + " to " + FramesText(range) + DroppedPromptsText(s, episodes);
  return SetEpisodes(std::move(episodes), description);
}

std::unique_ptr<Command> SplitEpisode(const dataset::Session& s, size_t i, int64_t frame) {
  const auto& ep = EpisodeAt(s, i);
  return SetEpisodes(dataset::SplitEpisode(s, ep.id, frame), "split " + ep.id + " at " + std::to_string(frame));
}

std::unique_ptr<Command> MoveEpisodeEdge(const dataset::Session& s, int64_t edge, int64_t to) {
  auto episodes = dataset::MoveEpisodeEdge(s, edge, to);
  const std::string description = "move " + dataset::EpisodeIdsAtEdge(s, edge) + " edge " + std::to_string(edge) +
                                  " to " + std::to_string(to) + DroppedPromptsText(s, episodes);
  return SetEpisodes(std::move(episodes), description);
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

std::string SetMotionOptionsCommand::Describe() const {
  const std::string fields = have_before_ ? ChangedFields(before_, after_) : "";
  return "change " + what_ + (fields.empty() ? "" : " (" + fields + ")");
}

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
