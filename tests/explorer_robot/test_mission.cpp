#include <catch2/catch.hpp>
#include <cmath>

#include "common/angle.h"
#include "explorer_robot/mission.h"

using namespace tether::explorer_robot;
using tether::common::Pose2;

namespace {
// A perfect unicycle driven by the mission, with a tracker fix every 0.1 s while `tracked`.
struct Harness {
  Mission mission;
  Pose2 pose{0, 0, 0};
  int64_t t = 1'000'000;
  bool tracked = true;
  MissionInputs in;
  int captures = 0;
  std::vector<std::pair<int, int>> taken;

  explicit Harness(std::vector<MissionWaypoint> w) : mission(std::move(w)) {}

  void run(double seconds, int base_station = 0) {
    const double dt = 0.02;
    for (int i = 0; i < static_cast<int>(seconds / dt) && !mission.done(); ++i) {
      t += static_cast<int64_t>(dt * 1e6);
      in.utime = t;
      in.pose = pose;
      in.base_station = base_station;
      in.base_tracking = true;
      if (tracked && (i % 5 == 0)) {
        in.last_fix_utime = t;
        in.last_fixed_pose = pose;
      }
      const MissionOutputs out = mission.step(in);
      if (out.request_capture) {
        taken.push_back({out.waypoint_id, out.heading_id});
        mission.captureStored();
      }
      pose = pose.compose({out.cmd.v * dt, 0.0, out.cmd.omega * dt});
    }
  }
};
}  // namespace

TEST_CASE("the mission visits every waypoint and captures every heading", "[mission]") {
  std::vector<MissionWaypoint> w = {
      {0, 0, 0.5, 0.0, {0.0}},
      {1,
       0,
       0.5,
       0.5,
       {0.0, tether::common::kPi / 2, tether::common::kPi, -tether::common::kPi / 2}},
      {2, 0, 0.0, 0.5, {tether::common::kPi}}};
  Harness h(w);
  h.run(120.0);
  REQUIRE(h.mission.done());
  CHECK(h.taken.size() == 6);
  CHECK(h.mission.waypointsDone() == 3);
  CHECK(std::hypot(h.pose.x - 0.0, h.pose.y - 0.5) < 0.02);
}

TEST_CASE("a resumed mission skips captures already taken", "[mission]") {
  std::vector<MissionWaypoint> w = {{0, 0, 0.3, 0.0, {0.0, 1.0}}, {1, 0, 0.6, 0.0, {0.0}}};
  Harness h(w);
  h.mission.markDone(0, 0);
  h.mission.markDone(0, 1);
  h.run(60.0);
  REQUIRE(h.mission.done());
  REQUIRE(h.taken.size() == 1);
  CHECK(h.taken[0] == std::make_pair(1, 0));
}

TEST_CASE("without tracker fixes the explorer stops, then recovers when they return", "[mission]") {
  std::vector<MissionWaypoint> w = {{0, 0, 2.0, 0.0, {0.0}}};
  Harness h(w);
  h.run(2.0);
  REQUIRE(h.mission.state() == Mission::State::kDriving);
  h.tracked = false;
  h.run(2.5);
  CHECK(h.mission.state() == Mission::State::kLost);
  const double x_stopped = h.pose.x;
  h.run(4.0);
  CHECK(h.pose.x == Approx(x_stopped).margin(1e-9));  // stands still while waiting
  h.run(8.0);
  CHECK(h.pose.x < x_stopped);  // then backs up towards the last tracked pose
  h.tracked = true;
  h.run(60.0);
  CHECK(h.mission.done());
  CHECK(h.taken.size() == 1);
}

TEST_CASE("a new leg waits until the base tracks from its station", "[mission]") {
  std::vector<MissionWaypoint> w = {{0, 0, 0.3, 0.0, {0.0}}, {1, 1, 0.6, 0.0, {0.0}}};
  Harness h(w);
  h.run(30.0, 0);
  CHECK(h.mission.state() == Mission::State::kWaitingForBase);
  CHECK(h.taken.size() == 1);
  h.run(30.0, 1);
  CHECK(h.mission.done());
  CHECK(h.taken.size() == 2);
}

TEST_CASE("via-points are driven through without captures", "[mission]") {
  std::vector<MissionWaypoint> w = {
      {0, 0, 0.4, 0.0, {0.0}}, {1, 0, 0.4, 0.4, {}}, {2, 0, 0.0, 0.4, {0.0}}};
  Harness h(w);
  h.run(60.0);
  REQUIRE(h.mission.done());
  CHECK(h.taken.size() == 2);
  CHECK(h.mission.waypointsDone() == 3);
}

TEST_CASE("a resumed mission keeps the via-points before its remaining work", "[mission]") {
  std::vector<MissionWaypoint> w = {
      {0, 0, 0.4, 0.0, {0.0}}, {1, 0, 0.4, 0.4, {}}, {2, 0, 0.0, 0.4, {0.0}}, {3, 0, 0.0, 0.8, {}}};
  Harness h(w);
  h.mission.markDone(0, 0);
  h.run(60.0);
  REQUIRE(h.mission.done());
  CHECK(h.taken.size() == 1);
  // The trailing via-point leads to no work: the robot stops at the last capture waypoint.
  CHECK(std::hypot(h.pose.x, h.pose.y - 0.4) < 0.03);
}

TEST_CASE("at a capture heading the tracker cannot see, the image is still taken", "[mission]") {
  // Fixes while driving and stopping, none once the robot stands at its capture heading.
  std::vector<MissionWaypoint> w = {{0, 0, 0.5, 0.0, {tether::common::kPi / 2}}};
  Harness h(w);
  for (int i = 0; i < 3000 && h.mission.state() != Mission::State::kSettlingForCapture; ++i)
    h.run(0.02);
  REQUIRE(h.mission.state() == Mission::State::kSettlingForCapture);
  h.tracked = false;
  h.run(20.0);
  CHECK(h.mission.done());
  CHECK(h.taken.size() == 1);
  CHECK(h.mission.unfixedCaptures() == 1);
}

TEST_CASE("lost where it was last tracked, the explorer turns on the spot", "[mission]") {
  std::vector<MissionWaypoint> w = {{0, 0, 2.0, 0.0, {0.0}}};
  Harness h(w);
  h.run(2.0);
  h.tracked = false;
  h.run(30.0);
  // It backed up to the last tracked position and then turned to look for the tracker.
  CHECK(std::abs(tether::common::angleDiff(h.pose.theta, 0.0)) > 0.5);
}
