#include "synthetic_walk.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "core/geometry/rotation.h"

namespace egonav::motion::testing {
namespace {
constexpr double kPi = std::numbers::pi;
double Approach(double value, double target, double max_step) {
  return value + std::clamp(target - value, -max_step, max_step);
}
}  // namespace

SyntheticWalk GenerateWalk(const std::vector<WalkPhase>& phases, const WalkParams& p) {
  SyntheticWalk out;
  const double dt = 1.0 / p.fps;
  const Eigen::Matrix3d body_from_cam = geometry::RobotFromCamera(p.mount_pitch_rad, p.mount_roll_rad);
  double x = 0, y = 0, heading = 0, speed = 0, yaw_rate = 0;
  double walk_envelope = 0;  // 0 standing .. 1 walking, eases the gaze wander in and out
  double bob_phase = 0;
  int64_t frame = 0;
  const double gaze_amp = p.gaze_amplitude_deg * kPi / 180.0;
  const double nod_amp = p.nod_amplitude_deg * kPi / 180.0;
  const double bob_amp = p.bob_std_m * std::sqrt(2.0);  // sinusoid with that std
  for (const WalkPhase& phase : phases) {
    const int64_t frames = static_cast<int64_t>(std::lround(phase.duration_s * p.fps));
    for (int64_t i = 0; i < frames; ++i, ++frame) {
      const double t = static_cast<double>(frame) * dt;
      if (frame > 0) {
        speed = Approach(speed, phase.speed_m_s, p.accel_m_s2 * dt);
        yaw_rate = Approach(yaw_rate, phase.yaw_rate_rad_s, p.yaw_accel_rad_s2 * dt);
        heading += yaw_rate * dt;
        x += speed * std::cos(heading) * dt;
        y += speed * std::sin(heading) * dt;
        bob_phase += 2 * kPi * p.bob_hz * dt;
      }
      const double gait = std::min(1.0, std::abs(speed) / p.reference_speed_m_s);
      const bool walking = phase.speed_m_s > 0.3;  // people look around while walking forward
      walk_envelope = Approach(walk_envelope, walking ? 1.0 : 0.0, dt / 1.5);
      const double ease = 0.5 - 0.5 * std::cos(kPi * walk_envelope);
      const double gaze = ease * gaze_amp *
                          (0.6 * std::sin(2 * kPi * t / 9.0) + 0.4 * std::sin(2 * kPi * t / 5.7 + 1.0));
      const double bob = gait * bob_amp * std::sin(bob_phase);
      const double nod = gait * nod_amp * std::sin(bob_phase + 0.5);

      const Eigen::Matrix3d head =
          (Eigen::AngleAxisd(heading + gaze, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(nod, Eigen::Vector3d::UnitY()))
              .toRotationMatrix();
      Eigen::Isometry3d world_from_cam = Eigen::Isometry3d::Identity();
      world_from_cam.linear() = head * body_from_cam;
      world_from_cam.translation() = Eigen::Vector3d(x, y, 1.6 + bob) +
                                     head * Eigen::Vector3d(p.camera_ahead_of_neck_m, 0, 0);
      out.poses.push_back({t, world_from_cam});
      out.intent.push_back(phase.intent);
    }
  }
  return out;
}

std::vector<WalkPhase> StandardScenario() {
  const Action stop{Linear::kStop, Angular::kStraight};
  const Action forward{Linear::kForward, Angular::kStraight};
  const Action backward{Linear::kBackward, Angular::kStraight};
  const Action turn_left{Linear::kStop, Angular::kLeft};
  return {{stop, 1.0, 0, 0},          {forward, 8.0, 0.65, 0},  {stop, 2.0, 0, 0},
          {turn_left, kPi / 2 / 0.8, 0, 0.8}, {stop, 1.5, 0, 0}, {backward, 1.2, -0.35, 0},
          {stop, 1.5, 0, 0},          {forward, 5.0, 0.65, 0},  {stop, 1.0, 0, 0}};
}

}  // namespace egonav::motion::testing
