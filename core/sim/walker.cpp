#include "core/sim/walker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/geometry/rotation.h"
#include "core/sim/rng.h"
#include "core/util/error.h"
#include "core/util/json_io.h"

namespace egonav::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr int kSubsteps = 4;  // body integration steps per frame

double WrapAngle(double a) { return std::remainder(a, 2.0 * kPi); }

struct BodyState {
  double x = 0, y = 0, yaw = 0;
  double v = 0, a = 0;        // forward velocity, acceleration
  double w = 0, alpha = 0;    // yaw rate, angular acceleration
};

// Jerk- and acceleration-limited tracking of a velocity target: the
// acceleration is the largest one that can still be brought back to zero by
// the jerk limit when the target is reached, so velocity curves are S-shaped.
void TrackVelocity(double target, double a_max, double j_max, double dt, double& vel, double& acc) {
  double err = target - vel;
  if (std::abs(err) < 1e-5 && std::abs(acc) <= 2.0 * j_max * dt) {
    vel = target;
    acc = 0;
    return;
  }
  double a_des = std::copysign(std::min(a_max, std::sqrt(2.0 * j_max * std::abs(err))), err);
  acc += std::clamp(a_des - acc, -j_max * dt, j_max * dt);
  double next = vel + acc * dt;
  // Never overshoot the target: land on it and release the acceleration.
  if ((target - next) * err < 0) {
    next = target;
    acc = 0;
  }
  vel = next;
}

void StepBody(BodyState& s, Intent intent, const WalkerOptions& o, double dt) {
  double v_target, w_target;
  NominalVelocity(intent, o, v_target, w_target);
  TrackVelocity(v_target, o.max_linear_accel_m_s2, o.max_linear_jerk_m_s3, dt, s.v, s.a);
  TrackVelocity(w_target, o.max_angular_accel_rad_s2, o.max_angular_jerk_rad_s3, dt, s.w, s.alpha);
  // Midpoint heading for the translation step.
  double yaw_mid = s.yaw + 0.5 * s.w * dt;
  s.x += s.v * std::cos(yaw_mid) * dt;
  s.y += s.v * std::sin(yaw_mid) * dt;
  s.yaw = WrapAngle(s.yaw + s.w * dt);
}

// Intent active at time t (the script padded with stop).
Intent IntentAt(const IntentScript& script, double t) {
  double end = 0;
  for (const IntentSegment& s : script) {
    end += s.duration_s;
    if (t < end) return s.intent;
  }
  return Intent::kStop;
}

// Piecewise-linear inverse CDF through (u, value) knots.
double InverseCdf(double u, const double (&us)[4], const double (&values)[4]) {
  for (int i = 1; i < 4; ++i)
    if (u <= us[i]) return values[i - 1] + (values[i] - values[i - 1]) * (u - us[i - 1]) / (us[i] - us[i - 1]);
  return values[3];
}

double MinJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

// Ornstein-Uhlenbeck process with stationary standard deviation `sigma`.
struct OuNoise {
  double value = 0;
  void Step(Rng& rng, double sigma, double tau_s, double dt) {
    double a = std::exp(-dt / tau_s);
    value = a * value + sigma * std::sqrt(1.0 - a * a) * rng.Normal();
  }
};

// Where the camera looks relative to the body: fixations joined by smooth
// head turns (or, hand-held, smaller re-aimings of the phone).
struct GazeProcess {
  double from_yaw = 0, to_yaw = 0, from_pitch = 0, to_pitch = 0;
  double start_t = 0, transition_s = 0, hold_until = 0;

  void Update(double t, Rng& rng, CameraStyle style, double base_pitch) {
    if (t < hold_until) return;
    double yaw = Yaw(t), pitch = Pitch(t);
    from_yaw = yaw;
    from_pitch = pitch;
    // |yaw offset| of the fixations; the head knots are tuned so that camera
    // heading vs direction of motion while walking has a median near 25 deg
    // and a 90th percentile near 51 deg (SPEC §7), sway included.
    static constexpr double kU[4] = {0.0, 0.5, 0.9, 1.0};
    static constexpr double kHeadDeg[4] = {0.0, 21.0, 46.0, 70.0};
    static constexpr double kPhoneDeg[4] = {0.0, 5.0, 11.0, 18.0};
    double mag = InverseCdf(rng.Uniform(), kU, style == CameraStyle::kHead ? kHeadDeg : kPhoneDeg) * kDeg;
    double sign = rng.Bernoulli(0.5) ? 1.0 : -1.0;
    to_yaw = sign * mag;
    if (style == CameraStyle::kHead)
      to_pitch = std::clamp(rng.Normal(base_pitch, 7.0 * kDeg), -10.0 * kDeg, 35.0 * kDeg);
    else
      to_pitch = base_pitch + rng.Normal(0.0, 2.0 * kDeg);
    start_t = t;
    double delta = std::max(std::abs(to_yaw - from_yaw), std::abs(to_pitch - from_pitch));
    // Head turns of ~100-150 deg/s peak; slower re-aiming of a phone.
    transition_s = (style == CameraStyle::kHead ? 0.25 : 0.4) + delta / (style == CameraStyle::kHead ? 1.6 : 0.8);
    hold_until = t + transition_s + rng.Uniform(0.5, 2.0);
  }
  double Yaw(double t) const { return from_yaw + (to_yaw - from_yaw) * MinJerk((t - start_t) / std::max(transition_s, 1e-9)); }
  double Pitch(double t) const {
    return from_pitch + (to_pitch - from_pitch) * MinJerk((t - start_t) / std::max(transition_s, 1e-9));
  }
};

struct StyleAmplitudes {
  double bob_m, sway_m, surge_m;
  double pitch_osc_rad, roll_osc_rad, yaw_osc_rad;
  double jitter_rad;
};

StyleAmplitudes AmplitudesFor(CameraStyle style) {
  switch (style) {
    case CameraStyle::kHead: return {0.040, 0.025, 0.010, 1.5 * kDeg, 2.0 * kDeg, 1.5 * kDeg, 0.4 * kDeg};
    case CameraStyle::kHandheld: return {0.022, 0.015, 0.008, 1.2 * kDeg, 1.5 * kDeg, 2.5 * kDeg, 0.3 * kDeg};
    // The thorax counter-rotates against the pelvis by a few degrees each
    // stride (more than a hand-held phone, which the arm steadies); a strap
    // leaves little jitter.
    case CameraStyle::kChest: return {0.030, 0.020, 0.010, 1.0 * kDeg, 1.5 * kDeg, 3.0 * kDeg, 0.15 * kDeg};
  }
  return {};
}

// Height of the camera above the floor at rest, and its mean downward pitch.
double RestHeight(const WalkerOptions& o) {
  switch (o.style) {
    case CameraStyle::kHead: return o.camera_height_m;
    case CameraStyle::kHandheld: return o.camera_height_m - o.handheld_below_eyes_m;
    case CameraStyle::kChest: return o.camera_height_m - o.chest_below_eyes_m;
  }
  return o.camera_height_m;
}

double MeanPitchDown(const WalkerOptions& o) {
  switch (o.style) {
    case CameraStyle::kHead: return 8.0 * kDeg;
    case CameraStyle::kHandheld: return o.handheld_pitch_down_deg * kDeg;
    case CameraStyle::kChest: return o.chest_pitch_down_deg * kDeg;
  }
  return 0;
}

Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

}  // namespace

std::string ToString(CameraStyle style) {
  switch (style) {
    case CameraStyle::kHead: return "head";
    case CameraStyle::kHandheld: return "handheld";
    case CameraStyle::kChest: return "chest";
  }
  return "?";
}

CameraStyle CameraStyleFromString(const std::string& name, const std::string& where) {
  for (CameraStyle style : {CameraStyle::kHead, CameraStyle::kHandheld, CameraStyle::kChest})
    if (name == ToString(style)) return style;
  throw Error("walk options", where, "unknown camera style '" + name + "' (expected head, handheld or chest)");
}

void WalkerOptions::Check() const {
  auto fail = [](const std::string& field, const std::string& problem) {
    throw Error("walk options", field, problem);
  };
  auto positive = [&](double x, const char* field, double max) {
    char range[64];
    std::snprintf(range, sizeof range, "must be a number in (0, %g]", max);  // "(0, 3]", not "(0, 3.000000]"
    if (!(x > 0) || !(x <= max)) fail(field, range);
  };
  positive(camera_height_m, "camera_height_m", 3.0);
  // A style's own offset is checked against the height only for that style:
  // a low camera height (a trajectory at a robot's height) is no phone's.
  auto mount = [&](double below_eyes_m, double pitch_down_deg, CameraStyle of, const char* below_field,
                   const char* pitch_field, const char* problem) {
    if (!(below_eyes_m >= 0) || (style == of && !(below_eyes_m < camera_height_m - 0.2))) fail(below_field, problem);
    if (!(pitch_down_deg >= -45 && pitch_down_deg <= 60)) fail(pitch_field, "must be between -45 and 60 degrees");
  };
  mount(handheld_below_eyes_m, handheld_pitch_down_deg, CameraStyle::kHandheld, "handheld_below_eyes_m",
        "handheld_pitch_down_deg", "must be at least 0 and leave the phone 0.2 m above the floor");
  mount(chest_below_eyes_m, chest_pitch_down_deg, CameraStyle::kChest, "chest_below_eyes_m", "chest_pitch_down_deg",
        "must be at least 0 and leave the camera 0.2 m above the floor");
  positive(walk_speed_m_s, "walk_speed_m_s", 3.0);
  positive(step_back_speed_m_s, "step_back_speed_m_s", 2.0);
  positive(turn_rate_rad_s, "turn_rate_rad_s", 4.0);
  positive(veer_rate_rad_s, "veer_rate_rad_s", 4.0);
  positive(max_linear_accel_m_s2, "max_linear_accel_m_s2", 20.0);
  positive(max_linear_jerk_m_s3, "max_linear_jerk_m_s3", 200.0);
  positive(max_angular_accel_rad_s2, "max_angular_accel_rad_s2", 50.0);
  positive(max_angular_jerk_rad_s3, "max_angular_jerk_rad_s3", 500.0);
  positive(step_frequency_hz, "step_frequency_hz", 5.0);
  if (!(camera_motion_scale >= 0 && camera_motion_scale <= 3))
    fail("camera_motion_scale", "must be between 0 and 3");
}

nlohmann::json ToJson(const WalkerOptions& o) {
  return {{"style", ToString(o.style)},
          {"camera_height_m", o.camera_height_m},
          {"handheld_below_eyes_m", o.handheld_below_eyes_m},
          {"handheld_pitch_down_deg", o.handheld_pitch_down_deg},
          {"chest_below_eyes_m", o.chest_below_eyes_m},
          {"chest_pitch_down_deg", o.chest_pitch_down_deg},
          {"walk_speed_m_s", o.walk_speed_m_s},
          {"step_back_speed_m_s", o.step_back_speed_m_s},
          {"turn_rate_rad_s", o.turn_rate_rad_s},
          {"veer_rate_rad_s", o.veer_rate_rad_s},
          {"max_linear_accel_m_s2", o.max_linear_accel_m_s2},
          {"max_linear_jerk_m_s3", o.max_linear_jerk_m_s3},
          {"max_angular_accel_rad_s2", o.max_angular_accel_rad_s2},
          {"max_angular_jerk_rad_s3", o.max_angular_jerk_rad_s3},
          {"step_frequency_hz", o.step_frequency_hz},
          {"camera_motion_scale", o.camera_motion_scale}};
}

WalkerOptions WalkerOptionsFromJson(const nlohmann::json& j, const std::string& where) {
  WalkerOptions o;
  JsonFields f(j, "walk options", where, "walker.");
  std::string style = ToString(o.style);
  f.Optional("style", style);
  o.style = CameraStyleFromString(style, where);
  f.Optional("camera_height_m", o.camera_height_m);
  f.Optional("handheld_below_eyes_m", o.handheld_below_eyes_m);
  f.Optional("handheld_pitch_down_deg", o.handheld_pitch_down_deg);
  f.Optional("chest_below_eyes_m", o.chest_below_eyes_m);
  f.Optional("chest_pitch_down_deg", o.chest_pitch_down_deg);
  f.Optional("walk_speed_m_s", o.walk_speed_m_s);
  f.Optional("step_back_speed_m_s", o.step_back_speed_m_s);
  f.Optional("turn_rate_rad_s", o.turn_rate_rad_s);
  f.Optional("veer_rate_rad_s", o.veer_rate_rad_s);
  f.Optional("max_linear_accel_m_s2", o.max_linear_accel_m_s2);
  f.Optional("max_linear_jerk_m_s3", o.max_linear_jerk_m_s3);
  f.Optional("max_angular_accel_rad_s2", o.max_angular_accel_rad_s2);
  f.Optional("max_angular_jerk_rad_s3", o.max_angular_jerk_rad_s3);
  f.Optional("step_frequency_hz", o.step_frequency_hz);
  f.Optional("camera_motion_scale", o.camera_motion_scale);
  f.RejectUnknown();
  return o;
}

void NominalVelocity(Intent intent, const WalkerOptions& o, double& v, double& w) {
  v = 0;
  w = 0;
  switch (intent) {
    case Intent::kStop: break;
    case Intent::kWalk: v = o.walk_speed_m_s; break;
    case Intent::kTurnLeft: w = o.turn_rate_rad_s; break;
    case Intent::kTurnRight: w = -o.turn_rate_rad_s; break;
    case Intent::kVeerLeft: v = o.walk_speed_m_s; w = o.veer_rate_rad_s; break;
    case Intent::kVeerRight: v = o.walk_speed_m_s; w = -o.veer_rate_rad_s; break;
    case Intent::kStepBack: v = -o.step_back_speed_m_s; break;
  }
}

motion::Action LabelFromBodyVelocity(double v, double w, const WalkerOptions& o) {
  motion::Action a;
  if (v > 0.5 * o.walk_speed_m_s) a.linear = motion::Linear::kForward;
  else if (v < -0.5 * o.step_back_speed_m_s) a.linear = motion::Linear::kBackward;
  if (w > 0.5 * o.veer_rate_rad_s) a.angular = motion::Angular::kLeft;
  else if (w < -0.5 * o.veer_rate_rad_s) a.angular = motion::Angular::kRight;
  return a;
}

std::vector<WalkFrame> SimulateWalker(const IntentScript& script, const WalkerOptions& o, double fps,
                                      double duration_s, uint64_t seed) {
  o.Check();
  if (!(fps > 0 && fps <= 1000)) throw Error("walk options", "fps", "must be in (0, 1000]");
  if (!(duration_s > 0 && duration_s <= 3600))
    throw Error("walk options", "duration_s", "must be in (0, 3600] seconds");
  const int n = static_cast<int>(std::lround(duration_s * fps));
  const double dt = 1.0 / fps;
  const double sub_dt = dt / kSubsteps;
  const StyleAmplitudes amp = AmplitudesFor(o.style);
  const double scale = o.camera_motion_scale;
  const bool head = o.style == CameraStyle::kHead;
  const bool chest = o.style == CameraStyle::kChest;
  const double height = RestHeight(o);
  const double base_pitch = MeanPitchDown(o);

  Rng rng(seed ^ 0x6A17E5ull);
  BodyState body;
  GazeProcess gaze;
  gaze.hold_until = rng.Uniform(0.3, 1.0);
  gaze.from_pitch = gaze.to_pitch = base_pitch;
  OuNoise jitter_yaw, jitter_pitch, jitter_roll, height_noise;
  double phase = rng.Uniform();  // step phase, cycles
  double gait = 0;               // smoothed walking activity in [0, 1]
  double lead = 0;               // gaze lead into turns, rad

  std::vector<WalkFrame> frames;
  frames.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const Intent intent = IntentAt(script, t);
    if (k > 0) {
      for (int s = 0; s < kSubsteps; ++s)
        StepBody(body, IntentAt(script, t - dt + (s + 0.5) * sub_dt), o, sub_dt);
      phase += o.step_frequency_hz * dt;
      jitter_yaw.Step(rng, amp.jitter_rad, 0.3, dt);
      jitter_pitch.Step(rng, amp.jitter_rad, 0.3, dt);
      jitter_roll.Step(rng, amp.jitter_rad, 0.3, dt);
      height_noise.Step(rng, 0.003, 1.0, dt);
    }
    if (!chest) gaze.Update(t, rng, o.style, base_pitch);  // a chest mount looks where the torso faces

    // Walking activity: full while walking at speed, partial while stepping
    // around during a turn in place; lags ~0.2 s like a real gait.
    double activity = std::max(std::clamp(std::abs(body.v) / o.walk_speed_m_s, 0.0, 1.0),
                               0.35 * std::clamp(std::abs(body.w) / o.turn_rate_rad_s, 0.0, 1.0));
    gait += (activity - gait) * (1.0 - std::exp(-dt / 0.2));
    // People look into a turn before and while making it (the torso does not).
    double lead_target = (head ? 0.35 : chest ? 0.0 : 0.1) * body.w;
    lead += (lead_target - lead) * (1.0 - std::exp(-dt / 0.3));

    const double step = 2.0 * kPi * phase;  // one cycle per step
    const double stride = 0.5 * step;       // one cycle per stride (two steps)
    const double g = gait * scale;
    double bob = g * amp.bob_m * (std::sin(step) + 0.25 * std::sin(2.0 * step + 0.7));
    double sway = g * amp.sway_m * std::sin(stride + 0.25 * kPi);
    double surge = g * amp.surge_m * std::sin(step + 1.2);
    double pitch_osc = g * amp.pitch_osc_rad * std::sin(step + 0.5);
    double roll_osc = g * amp.roll_osc_rad * std::sin(stride);
    double yaw_osc = g * amp.yaw_osc_rad * std::sin(stride + 1.0);

    double gaze_yaw = scale * (gaze.Yaw(t) + lead) + yaw_osc + scale * jitter_yaw.value;
    double pitch = base_pitch + scale * (gaze.Pitch(t) - base_pitch) + pitch_osc + scale * jitter_pitch.value;
    double roll = roll_osc + scale * jitter_roll.value;
    double cam_yaw = body.yaw + gaze_yaw;

    Eigen::Vector3d body_pos(body.x, body.y, 0);
    Eigen::Vector3d offset_body = head || chest ? Eigen::Vector3d(surge, sway, 0)
                                                : Eigen::Vector3d(0.30 + surge, -0.08 + sway, 0);
    Eigen::Vector3d pos = body_pos + Rz(body.yaw) * offset_body;
    if (head) pos += Rz(cam_yaw) * Eigen::Vector3d(0.08, 0, 0);   // eyes in front of the neck
    if (chest) pos += Rz(cam_yaw) * Eigen::Vector3d(0.12, 0, 0);  // on the sternum, turning with the torso
    pos.z() = height + bob + scale * height_noise.value;

    WalkFrame f;
    f.t_s = t;
    f.body_x_m = body.x;
    f.body_y_m = body.y;
    f.body_yaw_rad = body.yaw;
    f.v_m_s = body.v;
    f.w_rad_s = body.w;
    f.intent = intent;
    f.action = LabelFromBodyVelocity(body.v, body.w, o);
    f.gaze_yaw_offset_rad = WrapAngle(gaze_yaw);
    f.world_from_cam.linear() = Rz(cam_yaw) * Ry(pitch) * Rx(roll) * geometry::RobotFromOpticalLevel();
    f.world_from_cam.translation() = pos;
    frames.push_back(f);
  }
  return frames;
}

IntentScript RandomIntentScript(double duration_s, uint64_t seed, const WalkerOptions& o) {
  o.Check();
  if (!(duration_s > 0 && duration_s <= 3600))
    throw Error("walk options", "duration_s", "must be in (0, 3600] seconds");
  Rng rng(seed ^ 0x5C817Full);
  IntentScript script;
  BodyState s;
  double t = 0;
  const double plan_dt = 1.0 / 240.0;
  auto run = [&](Intent intent, double d) {
    script.push_back({intent, d});
    for (double u = 0; u < d; u += plan_dt) StepBody(s, intent, o, plan_dt);
    t += d;
  };
  // Signed angle from the heading to the direction back to the start.
  auto angle_home = [&]() { return WrapAngle(std::atan2(-s.y, -s.x) - s.yaw); };
  auto dist = [&]() { return std::hypot(s.x, s.y); };
  auto side = [&](double toward_home_above_m) {
    if (dist() > toward_home_above_m) return angle_home() >= 0 ? 1 : -1;
    return rng.Bernoulli(0.5) ? 1 : -1;
  };
  // Short walks get shorter segments so that every intent fits.
  const double k = std::clamp(duration_s / 20.0, 0.5, 1.0);

  run(Intent::kStop, rng.Uniform(0.5, 0.9));
  bool had_walk = false, had_turn = false, had_back = false;
  Intent prev = Intent::kStop;
  while (t < duration_s) {
    Intent next = Intent::kWalk;
    double d = 1.0;
    const bool need_turn = !had_turn && t > 0.2 * duration_s;
    const bool need_back = !had_back && t > 0.45 * duration_s;
    const bool moving = prev == Intent::kWalk || prev == Intent::kVeerLeft || prev == Intent::kVeerRight;
    if (prev == Intent::kStop || prev == Intent::kTurnLeft || prev == Intent::kTurnRight) {
      if (had_walk && (need_back || (!had_back && rng.Bernoulli(0.25)))) {
        next = Intent::kStepBack;
      } else if (prev == Intent::kStop && had_walk && (need_turn || dist() > 2.0 || rng.Bernoulli(0.4))) {
        int sgn = side(1.5);
        next = sgn > 0 ? Intent::kTurnLeft : Intent::kTurnRight;
        double angle = dist() > 1.5 ? std::clamp(std::abs(angle_home()), 0.7, 2.8) : rng.Uniform(0.8, 2.5);
        d = angle / o.turn_rate_rad_s + 0.3;
      } else {
        next = Intent::kWalk;
      }
    } else if (prev == Intent::kStepBack) {
      next = Intent::kStop;
    } else if (moving) {
      const bool heading_away = std::cos(angle_home()) < 0.3;
      if (need_turn || need_back || (dist() > 2.0 && std::cos(angle_home()) < 0.5)) {
        next = Intent::kStop;  // then turn back towards the start
      } else if (dist() > 2.5 && heading_away) {
        next = rng.Bernoulli(0.5) ? Intent::kStop : (side(0) > 0 ? Intent::kVeerLeft : Intent::kVeerRight);
      } else {
        double u = rng.Uniform();
        if (u < 0.3) next = Intent::kWalk;
        else if (u < 0.7) next = side(1.5) > 0 ? Intent::kVeerLeft : Intent::kVeerRight;
        else next = Intent::kStop;
      }
    }
    switch (next) {
      case Intent::kWalk: d = k * rng.Uniform(1.5, 3.0); break;
      case Intent::kVeerLeft:
      case Intent::kVeerRight: d = k * rng.Uniform(1.2, 2.5); break;
      case Intent::kStop: d = k * rng.Uniform(0.8, 1.4); break;
      case Intent::kStepBack: d = rng.Uniform(1.0, 1.5); break;
      default: break;  // turns: set above from the angle
    }
    if (next == Intent::kWalk || next == Intent::kVeerLeft || next == Intent::kVeerRight) {
      had_walk = true;
      // Shorten a walk that would end far from the start.
      for (;;) {
        BodyState trial = s;
        for (double u = 0; u < d; u += plan_dt) StepBody(trial, next, o, plan_dt);
        if (std::hypot(trial.x, trial.y) < 3.5 || d < 0.8) break;
        d *= 0.7;
      }
    }
    if (next == Intent::kTurnLeft || next == Intent::kTurnRight) had_turn = true;
    if (next == Intent::kStepBack) had_back = true;
    run(next, d);
    prev = next;
  }
  return script;
}

}  // namespace egonav::sim
