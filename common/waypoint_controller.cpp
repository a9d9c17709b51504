#include "common/waypoint_controller.h"

#include <algorithm>
#include <cmath>

#include "common/angle.h"

namespace tether::common {

namespace {
double clampMagnitude(double v, double lo, double hi) {
  const double m = std::clamp(std::abs(v), lo, hi);
  return v < 0 ? -m : m;
}
}  // namespace

VelocityCommand WaypointController::driveTo(const Pose2& pose, double x, double y,
                                            bool* arrived) const {
  const double dx = x - pose.x, dy = y - pose.y;
  const double dist = std::hypot(dx, dy);
  const double bearing_err = angleDiff(std::atan2(dy, dx), pose.theta);
  const double along = dist * std::cos(bearing_err);
  // Near the point without spinning on the spot the robot can only move along its heading:
  // once the point is abeam or behind, this is as close as it gets (else it would creep back
  // and forth past a point just off its line for ever).
  *arrived = dist < p_.position_tol || (dist < 3 * p_.position_tol && along <= 0.0);
  if (*arrived) return {};
  VelocityCommand c;
  c.omega = clampMagnitude(p_.k_omega * bearing_err, 0.0, p_.omega_max);
  // Close to the point a large bearing error just means we overshot sideways: creep, don't spin.
  if (std::abs(bearing_err) > p_.turn_in_place && dist > 3 * p_.position_tol) {
    c.omega = clampMagnitude(p_.k_omega * bearing_err, p_.min_omega, p_.omega_max);
    return c;
  }
  c.v = std::clamp(p_.k_v * along, -p_.v_max, p_.v_max);
  if (std::abs(c.v) < p_.min_v) c.v = along >= 0 ? p_.min_v : -p_.min_v;
  if (dist < 3 * p_.position_tol) c.omega = 0.0;  // no spinning on the spot at arrival
  return c;
}

VelocityCommand WaypointController::turnTo(const Pose2& pose, double theta, bool* arrived) const {
  const double err = angleDiff(theta, pose.theta);
  *arrived = std::abs(err) < p_.heading_tol;
  if (*arrived) return {};
  return {0.0, clampMagnitude(p_.k_omega * err, p_.min_omega, p_.omega_max)};
}

}  // namespace tether::common
