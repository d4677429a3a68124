#include "core/dataset/episodes.h"

#include <algorithm>
#include <cstdio>
#include <set>

#include "core/util/error.h"

namespace egonav::dataset {
namespace {

std::string RangeText(const FrameRange& r) {
  return "[" + std::to_string(r.begin) + ", " + std::to_string(r.end) + ")";
}

// Prompt spans of `prompts` clipped to `range`; empty ones dropped.
std::vector<PromptSpan> ClipPrompts(const std::vector<PromptSpan>& prompts, const FrameRange& range) {
  std::vector<PromptSpan> out;
  for (const PromptSpan& p : prompts) {
    FrameRange r{std::max(p.range.begin, range.begin), std::min(p.range.end, range.end)};
    if (r.end > r.begin) out.push_back({r, p.text});
  }
  return out;
}

}  // namespace

const std::string& PromptAt(const Episode& episode, int64_t frame) {
  for (auto p = episode.prompts.rbegin(); p != episode.prompts.rend(); ++p)
    if (p->range.Contains(frame)) return p->text;
  return episode.instruction;
}

size_t FindEpisode(const Session& session, const std::string& id) {
  for (size_t i = 0; i < session.episodes.size(); ++i)
    if (session.episodes[i].id == id) return i;
  throw Error("episode", id, "no such episode in the session");
}

std::vector<bool> FramesInEpisodes(const Session& session) {
  std::vector<bool> in(session.frames.size(), session.episodes.empty());
  for (const Episode& e : session.episodes)
    for (size_t k = 0; k < session.frames.size(); ++k)
      if (e.range.Contains(session.frames[k].index)) in[k] = true;
  return in;
}

std::string NextEpisodeId(const Session& session) {
  std::set<std::string> used;
  for (const Episode& e : session.episodes) used.insert(e.id);
  for (int i = 0;; ++i) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "ep%03d", i);
    if (!used.count(buf)) return buf;
  }
}

void CheckEpisodes(const Session& session, const std::vector<Episode>& episodes) {
  const FrameRange span = session.FrameSpan();
  std::set<std::string> ids;
  for (const Episode& e : episodes) {
    if (e.id.empty()) throw Error("episode", "", "id must not be empty");
    if (!ids.insert(e.id).second) throw Error("episode", e.id, "id is used twice");
    if (e.range.end <= e.range.begin) throw Error("episode", e.id, "range " + RangeText(e.range) + " is empty");
    if (e.range.begin < span.begin || e.range.end > span.end)
      throw Error("episode", e.id,
                  "range " + RangeText(e.range) + " lies outside the session's frames " + RangeText(span));
    for (const PromptSpan& p : e.prompts)
      if (p.range.end <= p.range.begin || p.range.begin < e.range.begin || p.range.end > e.range.end)
        throw Error("episode", e.id, "prompt '" + p.text + "' range " + RangeText(p.range) +
                                         " is empty or outside the episode " + RangeText(e.range));
  }
}

std::vector<Episode> SplitEpisode(const Session& session, const std::string& id, int64_t frame,
                                  const std::string& new_id) {
  const size_t i = FindEpisode(session, id);
  const Episode& e = session.episodes[i];
  if (frame <= e.range.begin || frame >= e.range.end)
    throw Error("episode", id,
                "cannot split at frame " + std::to_string(frame) + ": it must lie strictly inside " +
                    RangeText(e.range) + " so that both parts are non-empty");
  Episode first = e, second = e;
  second.id = new_id.empty() ? NextEpisodeId(session) : new_id;
  first.range.end = frame;
  second.range.begin = frame;
  first.prompts = ClipPrompts(e.prompts, first.range);
  second.prompts = ClipPrompts(e.prompts, second.range);
  std::vector<Episode> out = session.episodes;
  out[i] = std::move(first);
  out.insert(out.begin() + static_cast<std::ptrdiff_t>(i) + 1, std::move(second));
  CheckEpisodes(session, out);
  return out;
}

std::vector<Episode> TrimEpisode(const Session& session, const std::string& id, const FrameRange& range) {
  const size_t i = FindEpisode(session, id);
  std::vector<Episode> out = session.episodes;
  if (range.end <= range.begin) throw Error("episode", id, "cannot trim to the empty range " + RangeText(range));
  // Trimming keeps part of the episode; a range reaching past it had grown
  // the episode over its neighbours.
  if (range.begin < out[i].range.begin || range.end > out[i].range.end)
    throw Error("episode", id,
                "cannot trim " + RangeText(out[i].range) + " to " + RangeText(range) +
                    ": a trim keeps part of the episode (drag its edge in the episodes lane to extend it)");
  out[i].range = range;
  out[i].prompts = ClipPrompts(out[i].prompts, range);
  CheckEpisodes(session, out);
  return out;
}

std::string EpisodeIdsAtEdge(const Session& session, int64_t edge) {
  std::string ids;
  for (const Episode& e : session.episodes)
    if (e.range.begin == edge || e.range.end == edge) ids += (ids.empty() ? "" : "/") + e.id;
  return ids;
}

namespace {
bool Bounds(const Episode& e, int64_t edge) { return e.range.begin == edge || e.range.end == edge; }

// An episode an edge must not move into: not one it bounds, nor one that
// already shares frames with an episode it bounds (made so on purpose, "new
// from selection" over another: its edges had become immovable).
bool Obstacle(const Session& session, const Episode& other, int64_t edge) {
  if (Bounds(other, edge)) return false;
  return std::none_of(session.episodes.begin(), session.episodes.end(), [&](const Episode& e) {
    return Bounds(e, edge) && e.range.begin < other.range.end && other.range.begin < e.range.end;
  });
}

// The episode an edge moved from `edge` to `to` would run into, if any.
const Episode* EpisodeInTheWay(const Session& session, int64_t edge, int64_t to) {
  for (const Episode& e : session.episodes) {
    if (!Obstacle(session, e, edge)) continue;
    if (to > edge && e.range.begin >= edge && to > e.range.begin) return &e;
    if (to < edge && e.range.end <= edge && to < e.range.end) return &e;
  }
  return nullptr;
}
}  // namespace

EdgeLimits EpisodeEdgeLimits(const Session& session, int64_t edge) {
  const FrameRange span = session.FrameSpan();
  EdgeLimits limits{span.begin, span.end};
  bool found = false;
  for (const Episode& e : session.episodes) {
    if (e.range.end == edge) limits.first_frame = std::max(limits.first_frame, e.range.begin + 1);
    if (e.range.begin == edge) limits.last_frame = std::min(limits.last_frame, e.range.end - 1);
    found = found || Bounds(e, edge);
    // Nor into another episode: a drag had grown one over its neighbour,
    // whose frames were then exported twice.
    if (!Obstacle(session, e, edge)) continue;
    if (e.range.begin >= edge) limits.last_frame = std::min(limits.last_frame, e.range.begin);
    if (e.range.end <= edge) limits.first_frame = std::max(limits.first_frame, e.range.end);
  }
  if (!found) throw Error("episode", "", "no episode begins or ends at frame " + std::to_string(edge));
  return limits;
}

std::vector<Episode> MoveEpisodeEdge(const Session& session, int64_t edge, int64_t to) {
  std::vector<Episode> out = session.episodes;
  bool found = false;
  for (Episode& e : out) {
    if (e.range.begin != edge && e.range.end != edge) continue;
    found = true;
    const FrameRange before = e.range;
    if (e.range.begin == edge) e.range.begin = to;
    if (e.range.end == edge) e.range.end = to;
    if (e.range.end <= e.range.begin)
      throw Error("episode", e.id,
                  "cannot move its edge at frame " + std::to_string(edge) + " to " + std::to_string(to) +
                      ": " + RangeText(before) + " would become empty");
    e.prompts = ClipPrompts(e.prompts, e.range);
  }
  if (!found) throw Error("episode", "", "no episode begins or ends at frame " + std::to_string(edge));
  if (const Episode* other = EpisodeInTheWay(session, edge, to))
    throw Error("episode", EpisodeIdsAtEdge(session, edge),
                "cannot move its edge at frame " + std::to_string(edge) + " to " + std::to_string(to) +
                    ": it would run into " + other->id + " " + RangeText(other->range));
  CheckEpisodes(session, out);
  return out;
}

std::vector<Episode> AddEpisode(const Session& session, Episode episode) {
  if (episode.id.empty()) episode.id = NextEpisodeId(session);
  std::vector<Episode> out = session.episodes;
  out.push_back(std::move(episode));
  CheckEpisodes(session, out);
  return out;
}

std::vector<Episode> RemoveEpisode(const Session& session, const std::string& id) {
  const size_t i = FindEpisode(session, id);
  std::vector<Episode> out = session.episodes;
  out.erase(out.begin() + static_cast<std::ptrdiff_t>(i));
  return out;
}

}  // namespace egonav::dataset
