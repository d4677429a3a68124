// The two label layers of a session and their combination.
#include <algorithm>
#include <numeric>
#include <optional>
#include <string_view>

#include "core/dataset/session.h"
#include "core/util/error.h"

namespace egonav::dataset {
namespace {

// Positions [first, last) in `frames` covered by a range of source indices.
std::pair<size_t, size_t> PositionsOf(const std::vector<FrameRecord>& frames, const FrameRange& range) {
  auto by_index = [](const FrameRecord& f, int64_t i) { return f.index < i; };
  auto first = std::lower_bound(frames.begin(), frames.end(), range.begin, by_index);
  auto last = std::lower_bound(first, frames.end(), range.end, by_index);
  return {static_cast<size_t>(first - frames.begin()), static_cast<size_t>(last - frames.begin())};
}

// For each frame position, the index of the last correction covering it, or -1.
// Corrections are painted from the last to the first; each frame is painted at
// most once and painted frames are skipped through a union-find "next unpainted
// position" structure, so the cost is O(frames + corrections) up to the inverse
// Ackermann factor of path compression.
std::vector<int64_t> WinningCorrections(const Session& s) {
  const size_t n = s.frames.size();
  std::vector<int64_t> winner(n, -1);
  if (s.corrections.empty() || n == 0) return winner;
  std::vector<size_t> next(n + 1);
  std::iota(next.begin(), next.end(), size_t{0});
  auto find = [&](size_t p) {
    size_t root = p;
    while (next[root] != root) root = next[root];
    while (next[p] != root) p = std::exchange(next[p], root);
    return root;
  };
  const bool contiguous = s.frames.back().index - s.frames.front().index + 1 == static_cast<int64_t>(n);
  const int64_t base = s.frames.front().index;
  for (size_t c = s.corrections.size(); c-- > 0;) {
    const FrameRange& r = s.corrections[c].range;
    size_t first, last;
    if (contiguous) {
      first = static_cast<size_t>(std::clamp<int64_t>(r.begin - base, 0, static_cast<int64_t>(n)));
      last = static_cast<size_t>(std::clamp<int64_t>(r.end - base, 0, static_cast<int64_t>(n)));
    } else {
      std::tie(first, last) = PositionsOf(s.frames, r);
    }
    for (size_t p = find(first); p < last; p = find(p)) {
      winner[p] = static_cast<int64_t>(c);
      next[p] = p + 1;
    }
  }
  return winner;
}

const LabelCorrection* LastCovering(const Session& s, int64_t frame_index) {
  for (size_t c = s.corrections.size(); c-- > 0;)
    if (s.corrections[c].range.Contains(frame_index)) return &s.corrections[c];
  return nullptr;
}

size_t RequirePosition(const Session& s, int64_t frame_index) {
  auto pos = s.FramePosition(frame_index);
  if (!pos) {
    FrameRange span = s.FrameSpan();
    throw Error("session", "frame " + std::to_string(frame_index),
                "no such frame (the session holds frames [" + std::to_string(span.begin) + ", " +
                    std::to_string(span.end) + "))");
  }
  return *pos;
}

}  // namespace

const char* ToString(LabelSource source) {
  return source == LabelSource::kManual ? "manual" : "automatic";
}

std::optional<size_t> Session::FramePosition(int64_t frame_index) const {
  if (frames.empty()) return std::nullopt;
  const int64_t offset = frame_index - frames.front().index;
  if (offset >= 0 && offset < static_cast<int64_t>(frames.size()) && frames[offset].index == frame_index)
    return static_cast<size_t>(offset);
  auto it = std::lower_bound(frames.begin(), frames.end(), frame_index,
                             [](const FrameRecord& f, int64_t i) { return f.index < i; });
  if (it == frames.end() || it->index != frame_index) return std::nullopt;
  return static_cast<size_t>(it - frames.begin());
}

FrameRange Session::FrameSpan() const {
  if (frames.empty()) return {};
  return {frames.front().index, frames.back().index + 1};
}

motion::Action Session::FinalAction(int64_t frame_index) const {
  size_t pos = RequirePosition(*this, frame_index);
  if (const LabelCorrection* c = LastCovering(*this, frame_index)) return c->action;
  return frames[pos].signals.action;
}

LabelSource Session::SourceOf(int64_t frame_index) const {
  RequirePosition(*this, frame_index);
  return LastCovering(*this, frame_index) ? LabelSource::kManual : LabelSource::kAutomatic;
}

std::vector<motion::Action> Session::FinalActions() const {
  std::vector<int64_t> winner = WinningCorrections(*this);
  std::vector<motion::Action> actions(frames.size());
  for (size_t p = 0; p < frames.size(); ++p)
    actions[p] = winner[p] >= 0 ? corrections[winner[p]].action : frames[p].signals.action;
  return actions;
}

std::vector<LabelSource> Session::FinalSources() const {
  std::vector<int64_t> winner = WinningCorrections(*this);
  std::vector<LabelSource> sources(frames.size());
  for (size_t p = 0; p < frames.size(); ++p)
    sources[p] = winner[p] >= 0 ? LabelSource::kManual : LabelSource::kAutomatic;
  return sources;
}

std::vector<geometry::RelativeMotion> RelativeMotions(const Session& session) {
  std::vector<geometry::RelativeMotion> motions;
  motions.reserve(session.frames.size());
  for (const FrameRecord& f : session.frames) motions.push_back(f.motion);
  return motions;
}

MountingSource MountingSourceOf(const Session& session) {
  if (session.mounting.estimated) return MountingSource::kEstimated;
  return session.motion.estimate_mounting ? MountingSource::kLevelAssumed : MountingSource::kPreset;
}

namespace {
struct MountingSourceName {
  MountingSource source;
  const char* name;         // JSON
  const char* description;  // for people
};
constexpr MountingSourceName kMountingSourceNames[] = {
    {MountingSource::kEstimated, "estimated", "estimated from the trajectory"},
    {MountingSource::kPreset, "preset", "as the preset gives it"},
    {MountingSource::kLevelAssumed, "level_assumed", "not estimated: level assumed"},
};
const MountingSourceName& NameOf(MountingSource source) {
  for (const MountingSourceName& n : kMountingSourceNames)
    if (n.source == source) return n;
  return kMountingSourceNames[0];
}
}  // namespace

const char* ToString(MountingSource source) { return NameOf(source).name; }
const char* Describe(MountingSource source) { return NameOf(source).description; }

std::optional<MountingSource> MountingSourceFromString(std::string_view name) {
  for (const MountingSourceName& n : kMountingSourceNames)
    if (name == n.name) return n.source;
  return std::nullopt;
}

void RecomputeAutomaticLabels(Session& session) {
  if (session.frames.empty()) return;
  double fps = session.source.fps;
  if (!(fps > 0)) {
    std::vector<double> dt;
    for (size_t k = 1; k < session.frames.size(); ++k)
      dt.push_back(session.frames[k].t_s - session.frames[k - 1].t_s);
    if (!dt.empty()) {
      std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
      if (dt[dt.size() / 2] > 0) fps = 1.0 / dt[dt.size() / 2];
    }
  }
  if (!(fps > 0))
    throw Error("session", "source.fps", "frame rate unknown (0 and no increasing timestamps)");
  motion::MotionResult result = motion::RunMotionPipeline(RelativeMotions(session), session.motion, fps);
  if (result.frames.size() != session.frames.size())
    throw Error("session", "", "motion pipeline returned " + std::to_string(result.frames.size()) +
                                   " frames for " + std::to_string(session.frames.size()));
  for (size_t k = 0; k < session.frames.size(); ++k) session.frames[k].signals = result.frames[k];
  session.mounting = result.mounting;
  session.gaze_off_path_median_deg = result.gaze_off_path_median_deg;
  const std::string prefix = kMotionWarningPrefix;
  std::erase_if(session.warnings, [&](const std::string& w) { return w.rfind(prefix, 0) == 0; });
  for (const std::string& w : result.warnings)
    session.warnings.push_back(w.rfind(prefix, 0) == 0 ? w : prefix + w);
}

AutomaticLabels SaveAutomaticLabels(const Session& session) {
  AutomaticLabels saved{session.mounting, session.gaze_off_path_median_deg, {}, session.warnings};
  saved.signals.reserve(session.frames.size());
  for (const FrameRecord& f : session.frames) saved.signals.push_back(f.signals);
  return saved;
}

void RestoreAutomaticLabels(Session& session, const AutomaticLabels& saved) {
  session.mounting = saved.mounting;
  session.gaze_off_path_median_deg = saved.gaze_off_path_median_deg;
  session.warnings = saved.warnings;
  for (size_t k = 0; k < session.frames.size() && k < saved.signals.size(); ++k)
    session.frames[k].signals = saved.signals[k];
}

}  // namespace egonav::dataset
