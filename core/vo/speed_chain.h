// Scale carried from one keyframe interval to the next (SPEC §2's speed
// proxy, made consistent along a walk).
//
// A keyframe interval's parallax rate (RelativeMotion::parallax_rate_px_s) is
// speed over scene range, measured afresh each interval on whatever points E
// kept: where the view's depth changes, or at low parallax (a slow walk, a
// sway on the spot, where it is off by ~x1.5 either way), it misleads. The
// keyframe an interval starts from has points whose ranges the interval
// before triangulated, in that interval's baseline; fitting this interval's
// motion to them (FitScaledMotion in two_view.h) gives the ratio of the two
// baselines, hence of the two speeds. Chaining those ratios gives speeds with
// one unknown scale per chain; fusing them with the parallax rates (least
// squares in log space, each term weighted by its uncertainty) keeps the
// rates' level and the links' consistency. A chain breaks where no fit links
// two intervals (too few shared points: a long turn on the spot, a failure).
#pragma once

#include <vector>

namespace egonav::vo {

struct IntervalSpeedEvidence {
  double log_rate = 0;        // natural log of the interval's parallax rate (px/s)
  double log_rate_sigma = 1;  // its 1-sigma uncertainty (log units, > 0)
  // Link to the interval before (same chain): log(speed_k / speed_{k-1}).
  bool linked = false;
  double log_step = 0;
  double log_step_sigma = 1;  // > 0 when linked
  // The interval's speed from the floor (floor_plane.h): natural log of its
  // baseline in camera heights over its length. Its unit differs from the
  // rates' by one factor for the whole video, which the fusion finds.
  bool has_floor_speed = false;
  double log_floor_speed = 0;
  double log_floor_speed_sigma = 1;  // > 0 when has_floor_speed
};

// The fused log speed of every interval (log px/s, the rates' unit): per
// chain (a run of linked intervals; the first interval is never linked), x
// minimises sum ((x_k - log_rate_k) / sigma_k)^2 +
// sum over links ((x_k - x_{k-1} - log_step_k) / step_sigma_k)^2.
// An interval linked to neither neighbour keeps its rate. With floor speeds,
// x and one offset c (the unit between them, shared by every chain) minimise
// that plus sum over them ((x_k + c - log_floor_speed_k) / floor_sigma_k)^2,
// so the floor sets each chain's level relative to the others: a chain that
// starts after a turn on the spot facing a far wall is not slow for it.
std::vector<double> FuseIntervalSpeeds(const std::vector<IntervalSpeedEvidence>& intervals);

}  // namespace egonav::vo
