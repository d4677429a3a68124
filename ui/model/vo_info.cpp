#include "ui/model/vo_info.h"

#include <algorithm>
#include <cstdio>

namespace egonav::ui {
namespace {

const dataset::FrameRecord* FrameWithIndex(const dataset::Session& session, int64_t index) {
  auto it = std::lower_bound(session.frames.begin(), session.frames.end(), index,
                             [](const dataset::FrameRecord& f, int64_t i) { return f.index < i; });
  return it != session.frames.end() && it->index == index ? &*it : nullptr;
}

}  // namespace

std::string VoInfoText(const dataset::Session& session, size_t position, const VoInfoOverlay* overlay) {
  if (position >= session.frames.size()) return {};
  const dataset::FrameRecord& here = session.frames[position];
  const vo::FrameDiagnostics& d = here.vo;
  const dataset::FrameRecord* measured = d.measured ? &here : nullptr;
  if (!measured && overlay && overlay->frame != here.index) {
    const dataset::FrameRecord* other = FrameWithIndex(session, overlay->frame);
    if (other && other->vo.measured) measured = other;
  }
  char numbers[128] = "matches -   inliers -\nparallax -";
  if (measured) {
    int matches = measured->vo.matches, inliers = measured->vo.inliers;
    if (overlay && overlay->frame == measured->index) {  // the counts of the points drawn
      matches = overlay->matches;
      inliers = overlay->inliers;
    }
    char at[32] = "";
    if (measured != &here) std::snprintf(at, sizeof(at), "   (frame %lld)", static_cast<long long>(measured->index));
    std::snprintf(numbers, sizeof(numbers), "matches %d   inliers %d (%.0f%%)%s\nparallax %.1f px", matches, inliers,
                  matches > 0 ? 100.0 * inliers / matches : 0.0, at, measured->vo.parallax_px);
  }
  // Whether the points drawn are VO's own or recomputed for the viewer, and
  // which frame pair they belong to when it is not this frame's.
  char drawn[96] = "";
  if (overlay && overlay->frame != here.index)
    std::snprintf(drawn, sizeof(drawn), "\noverlay: frame %lld vs keyframe %lld, as VO measured it",
                  static_cast<long long>(overlay->frame), static_cast<long long>(overlay->keyframe));
  else if (overlay)
    std::snprintf(drawn, sizeof(drawn), "\noverlay: %s", overlay->from_log ? "as VO measured it" : "recomputed (no feature log)");
  char text[320];
  std::snprintf(text, sizeof(text), "frame %lld   t %.2f s\n%s%s   keyframe %lld\n%s%s",
                static_cast<long long>(here.index), here.t_s, vo::ToString(d.status),
                d.measured ? "" : " (interpolated: frame stride)", static_cast<long long>(d.keyframe), numbers, drawn);
  return text;
}

}  // namespace egonav::ui
