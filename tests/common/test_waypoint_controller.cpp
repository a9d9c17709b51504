#include <catch2/catch.hpp>
#include <cmath>

#include "common/angle.h"
#include "common/waypoint_controller.h"

using tether::common::Pose2;
using tether::common::WaypointController;

namespace {
// Unicycle integration of the commands at 50 Hz; returns the seconds to arrival (or -1).
double driveUntilArrived(const WaypointController& c, Pose2& pose, double x, double y,
                         double max_s = 120.0) {
  const double dt = 0.02;
  for (double t = 0.0; t < max_s; t += dt) {
    bool arrived = false;
    const auto cmd = c.driveTo(pose, x, y, &arrived);
    if (arrived) return t;
    pose.theta += cmd.omega * dt;
    pose.x += cmd.v * std::cos(pose.theta) * dt;
    pose.y += cmd.v * std::sin(pose.theta) * dt;
  }
  return -1.0;
}
}  // namespace

TEST_CASE("waypoint controller arrives from every side, close targets included",
          "[common][controller]") {
  const WaypointController c;
  const double tol = c.params().position_tol;
  for (const double dist : {0.015, 0.025, 0.05, 0.14, 1.0}) {
    for (int b = 0; b < 16; ++b) {
      const double bearing = b * tether::common::kPi / 8;
      INFO("target " << dist << " m away at bearing " << bearing);
      Pose2 pose(1.0, 2.0, 0.3);
      const double x = pose.x + dist * std::cos(pose.theta + bearing);
      const double y = pose.y + dist * std::sin(pose.theta + bearing);
      const double t = driveUntilArrived(c, pose, x, y);
      REQUIRE(t >= 0.0);
      // Arrival means close: within the tolerance, or abeam of the point within 3 tolerances.
      CHECK(std::hypot(x - pose.x, y - pose.y) < 3 * tol);
      CHECK(t < 10.0 + dist / c.params().v_max * 2.0);
    }
  }
}

TEST_CASE("waypoint controller turns to a heading and stops there", "[common][controller]") {
  const WaypointController c;
  for (const double target : {0.0, 1.0, -2.5, 3.1}) {
    Pose2 pose(0, 0, 0.4);
    bool arrived = false;
    for (int k = 0; k < 5000 && !arrived; ++k) {
      const auto cmd = c.turnTo(pose, target, &arrived);
      CHECK(cmd.v == 0.0);
      pose.theta += cmd.omega * 0.02;
    }
    CHECK(arrived);
    CHECK(std::abs(tether::common::angleDiff(target, pose.theta)) < c.params().heading_tol);
  }
}
