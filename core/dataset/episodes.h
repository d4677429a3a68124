// Editing the episodes of a session: pure functions that return the new
// episode list (the GUI wraps them in undoable commands, the CLI applies them
// directly). Each validates its arguments and throws Error naming the episode
// and the problem; the input session is never modified.
//
//   session.episodes = SplitEpisode(session, "ep000", 1800);   // ep000 = [b, 1800), ep001 = [1800, e)
//   session.episodes = TrimEpisode(session, "ep001", {1900, 3600});
//
// Prompt spans follow their episode: they are clipped to the new range(s) and
// dropped where nothing remains. Ranges are half-open source frame indices and
// must lie within Session::FrameSpan().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/dataset/session.h"

namespace egonav::dataset {

// Index of the episode `id` in session.episodes; throws Error if absent.
size_t FindEpisode(const Session& session, const std::string& id);

// Per frame of session.frames: whether some episode holds it (what exports);
// every frame of a session without episodes.
std::vector<bool> FramesInEpisodes(const Session& session);

// The language prompt in effect at `frame`: the last of the episode's prompt
// spans that holds it (a later span refines an earlier one), else the
// episode's instruction.
const std::string& PromptAt(const Episode& episode, int64_t frame);

// The first free id of the form "ep000", "ep001", ...
std::string NextEpisodeId(const Session& session);

// Splits episode `id` at source frame `frame` (begin < frame < end): the first
// part keeps the id, the second gets `new_id` (default: NextEpisodeId), the
// same instruction and tags, and is inserted right after the first. Each part
// keeps the prompts over its frames, clipped: one across `frame` is in both.
std::vector<Episode> SplitEpisode(const Session& session, const std::string& id, int64_t frame,
                                  const std::string& new_id = "");

// Sets the range of episode `id` to `range`: non-empty and within the
// episode's own range (a trim keeps part of it; MoveEpisodeEdge extends it).
std::vector<Episode> TrimEpisode(const Session& session, const std::string& id, const FrameRange& range);

// Moves every episode edge at source frame `edge` to `to`: the boundary two
// episodes share after a split moves as one (the studio's boundary drag), and
// so do edges that merely coincide (they look like one edge on the strip).
// Prompts are clipped to the new ranges. Throws Error when no episode begins
// or ends at `edge`, or when an episode would become empty.
std::vector<Episode> MoveEpisodeEdge(const Session& session, int64_t edge, int64_t to);

// The ids of the episodes that begin or end at `edge`, joined: "ep000/ep001".
std::string EpisodeIdsAtEdge(const Session& session, int64_t edge);

// The frames an edge can move to with MoveEpisodeEdge, both included.
struct EdgeLimits {
  int64_t first_frame = 0, last_frame = 0;
};
// Where the edge at `edge` can go: each episode it bounds keeps at least one
// frame, no edge moves into another episode (up to its first or last frame),
// and every edge stays within the session's frames. Throws Error when
// no episode begins or ends at `edge`.
EdgeLimits EpisodeEdgeLimits(const Session& session, int64_t edge);

// Appends an episode (id empty: NextEpisodeId); validates id and range.
std::vector<Episode> AddEpisode(const Session& session, Episode episode);

std::vector<Episode> RemoveEpisode(const Session& session, const std::string& id);

// Throws Error for an invalid episode list: empty or repeated ids, empty ranges
// or ranges outside the session's frames, prompts outside their episode.
void CheckEpisodes(const Session& session, const std::vector<Episode>& episodes);

}  // namespace egonav::dataset
