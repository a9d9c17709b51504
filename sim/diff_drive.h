#pragma once
// A differential-drive body commanded with (v, ω). The speeds follow the command under
// acceleration limits; the true motion follows the speeds with multiplicative noise, and is
// integrated exactly along circular arcs.

#include <random>

#include "common/pose2.h"

namespace tether::sim {

struct DiffDriveParams {
  double wheelbase = 0.40;     // m, true distance between the wheels
  double max_v = 0.6;          // m/s; larger commands are clamped
  double max_omega = 1.5;      // rad/s; larger commands are clamped
  double max_accel = 0.8;      // m/s²
  double max_alpha = 3.0;      // rad/s²
  double v_noise = 0.02;       // fraction: true speed = speed * (1 + N(0, v_noise²)), per step
  double omega_noise = 0.02;   // fraction, likewise for the turn rate
  double reject_v = 3.0;       // m/s: commands faster than this are rejected as absurd
  double reject_omega = 10.0;  // rad/s: likewise
};

struct DriveCommand {
  double v = 0.0;      // m/s
  double omega = 0.0;  // rad/s
};

// The true wheel travels of one step, fed to the odometry model.
struct WheelTravel {
  double left = 0.0;   // m
  double right = 0.0;  // m
};

class DiffDrive {
 public:
  DiffDrive(const DiffDriveParams& params, const common::Pose2& start);

  // True when the command is acceptable (finite, not absurd); it is then held until the next.
  bool setCommand(const DriveCommand& cmd);
  void stop() { cmd_ = {}; }

  // The pose this step would reach (without committing), and the wheel travels it implies.
  // rng may be null (noiseless).
  common::Pose2 propose(double dt, std::mt19937_64* rng, WheelTravel* travel, double* v_out,
                        double* omega_out) const;
  // Commits a proposed step (the caller checked collisions).
  void commit(const common::Pose2& pose, double v, double omega);
  // The body hit something: it stays where it is and its speeds drop to zero.
  void block() { v_ = omega_ = 0.0; }

  // An external disturbance of the true heading (a cable jolt), invisible to the encoders.
  void jolt(double dtheta) { pose_ = common::Pose2(pose_.x, pose_.y, pose_.theta + dtheta); }
  void teleport(const common::Pose2& pose) {
    pose_ = pose;
    v_ = omega_ = 0.0;
  }

  const common::Pose2& pose() const { return pose_; }
  double v() const { return v_; }
  double omega() const { return omega_; }
  const DriveCommand& command() const { return cmd_; }
  const DiffDriveParams& params() const { return params_; }

 private:
  DiffDriveParams params_;
  common::Pose2 pose_;
  double v_ = 0.0, omega_ = 0.0;  // current (ramped) speeds
  DriveCommand cmd_;
};

// Exact integration of constant (v, ω) for dt from pose.
common::Pose2 integrateArc(const common::Pose2& pose, double v, double omega, double dt);

}  // namespace tether::sim
