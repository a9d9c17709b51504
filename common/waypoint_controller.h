#pragma once
// Drives a differential-drive robot to a point, then turns it to a heading, on its pose
// estimate: turn in place while the bearing error is large, otherwise drive with a proportional
// turn. Velocities are limited; the output is a (v, ω) command.

#include "common/pose2.h"

namespace tether::common {

struct ControllerParams {
  double v_max = 0.25;          // m/s
  double omega_max = 0.8;       // rad/s
  double k_v = 1.0;             // 1/s, speed per metre to go
  double k_omega = 2.0;         // 1/s, turn rate per radian of error
  double position_tol = 0.01;   // m, arrival
  double heading_tol = 0.01;    // rad, arrival at a capture heading
  double turn_in_place = 0.35;  // rad, bearing error above which the robot turns on the spot
  double min_v = 0.02;          // m/s, so that the last centimetres do not take forever
  double min_omega = 0.05;      // rad/s
};

struct VelocityCommand {
  double v = 0.0;
  double omega = 0.0;
};

class WaypointController {
 public:
  explicit WaypointController(ControllerParams p = {}) : p_(p) {}
  const ControllerParams& params() const { return p_; }

  // Command towards (x, y); sets *arrived (command then zero) within position_tol, or within
  // 3 position_tol once the point is abeam or behind.
  VelocityCommand driveTo(const Pose2& pose, double x, double y, bool* arrived) const;
  // Command turning towards world heading `theta`; sets *arrived within heading_tol.
  VelocityCommand turnTo(const Pose2& pose, double theta, bool* arrived) const;

 private:
  ControllerParams p_;
};

}  // namespace tether::common
