#include <catch2/catch.hpp>
#include <cmath>

#include "common/angle.h"
#include "sim/simulation.h"
#include "sim/top_down_map.h"

using tether::common::Pose2;
using namespace tether::sim;

namespace {

struct Trace {
  std::vector<double> values;
  bool operator==(const Trace& o) const { return values == o.values; }
};

// Scripted commands at fixed simulation times; records odometry, truth and laser.
Trace run(uint64_t seed) {
  SimulationOptions opt;
  opt.seed = seed;
  Simulation sim(loadWorld("tiny"), opt);
  Trace tr;
  for (int k = 0; k < 400; ++k) {
    if (k % 20 == 0) sim.command(RobotId::kExplorer, {0.2, k % 40 == 0 ? 0.5 : -0.4});
    const StepEvents ev = sim.step();
    if (ev.odom_due) {
      const auto s = sim.takeOdometry(RobotId::kExplorer);
      tr.values.insert(tr.values.end(), {s.pose.x, s.pose.y, s.pose.theta, s.d_left, s.d_right});
      const auto& t = sim.truePose(RobotId::kExplorer);
      tr.values.insert(tr.values.end(), {t.x, t.y, t.theta});
    }
    if (ev.laser_due) {
      const auto scan = sim.laserScan();
      tr.values.insert(tr.values.end(), scan.begin(), scan.begin() + 64);
    }
  }
  const cv::Mat img = sim.renderExplorerCamera();
  tr.values.push_back(cv::sum(img)[0]);
  return tr;
}

}  // namespace

TEST_CASE("simulation runs are identical for a fixed seed and differ for another",
          "[sim][simulation]") {
  const Trace a = run(42), b = run(42), c = run(43);
  CHECK(a.values.size() > 1000u);
  CHECK(a == b);
  CHECK_FALSE(a == c);
}

TEST_CASE("simulation publishes on schedule from the fixed epoch", "[sim][simulation]") {
  Simulation sim(loadWorld("tiny"));
  CHECK(sim.utime() == 1000000);
  int odom = 0, laser = 0;
  for (int k = 0; k < 100; ++k) {  // one second at 100 Hz
    const StepEvents ev = sim.step();
    odom += ev.odom_due;
    laser += ev.laser_due;
  }
  CHECK(sim.utime() == 2000000);
  CHECK(odom == 50);
  CHECK(laser == 10);
  // At rest, odometry does not drift.
  CHECK(sim.takeOdometry(RobotId::kBase).pose.x == Approx(sim.world().base_start.x));
}

TEST_CASE("commands time out, bad commands are rejected and walls stop a robot",
          "[sim][simulation]") {
  Simulation sim(loadWorld("tiny"));
  CHECK_FALSE(sim.command(RobotId::kExplorer, {std::nan(""), 0}));
  CHECK_FALSE(sim.command(RobotId::kExplorer, {50.0, 0}));
  CHECK(sim.counters().commands_rejected == 2);
  // Drive towards the +x wall (2.5 m away from x = 1.5, body radius 0.2) and keep commanding.
  for (int k = 0; k < 800; ++k) {
    if (k % 10 == 0) sim.command(RobotId::kExplorer, {0.5, 0});
    sim.step();
  }
  const Pose2 p = sim.truePose(RobotId::kExplorer);
  CHECK(sim.counters().collisions[1] > 0);
  CHECK(sim.world().clearance(p.translation()) >= sim.world().explorer.radius - 1e-9);
  CHECK(p.x > 2.0);
  // No more commands: after the 0.5 s timeout the robot stays put.
  sim.command(RobotId::kExplorer, {-0.3, 0});
  for (int k = 0; k < 100; ++k) sim.step();
  const Pose2 q = sim.truePose(RobotId::kExplorer);
  for (int k = 0; k < 200; ++k) sim.step();
  CHECK(sim.counters().command_timeouts == 1);
  CHECK((sim.truePose(RobotId::kExplorer).translation() - q.translation()).norm() < 1e-12);
}

TEST_CASE("crossing the cable jolts the true heading but not the odometry", "[sim][simulation]") {
  World w = loadWorld("two_rooms");
  REQUIRE(w.hazards.size() == 1u);
  // Put the explorer in room 2 just before the cable, heading +x.
  w.explorer_start = Pose2(5.0, 2.0, 0.0);
  SimulationOptions opt;
  Simulation sim(w, opt);
  for (int k = 0; k < 500; ++k) {
    if (k % 10 == 0) sim.command(RobotId::kExplorer, {0.3, 0});
    sim.step();
  }
  CHECK(sim.counters().hazard_crossings == 1);
  const double truth = sim.truePose(RobotId::kExplorer).theta;
  const double odo = sim.odometry(RobotId::kExplorer).pose.theta;
  CHECK(std::abs(tether::common::angleDiff(truth, odo) - w.hazards[0].heading_jolt) < 0.02);
}

TEST_CASE("the top-down map transform maps world bounds to the margin", "[sim][map]") {
  const World w = loadWorld("two_rooms");
  const MapTransform t = mapTransformFor(w, 50.0, 20);
  const auto [lo, hi] = w.bounds();
  CHECK(t.toPixel({lo.x(), hi.y()}).isApprox(Eigen::Vector2d(20, 20)));
  CHECK(t.toPixel({hi.x(), lo.y()}).isApprox(Eigen::Vector2d(20 + 50 * 8.0, 20 + 50 * 4.0)));
  const Eigen::Vector2d p(3.3, 1.7);
  CHECK(t.toWorld(t.toPixel(p)).isApprox(p));
  const cv::Mat img = drawTopDownMap(w, t);
  CHECK(img.cols == t.width);
  CHECK(img.rows == t.height);
  // A wall pixel is dark, the middle of a room is not.
  const cv::Point wall = t.point({0.0, 1.0});
  const cv::Point floor = t.point({1.0, 3.0});
  const cv::Vec3b wp = img.at<cv::Vec3b>(wall);
  CHECK(std::min({wp[0], wp[1], wp[2]}) < 100);
  CHECK(img.at<cv::Vec3b>(floor)[1] > 200);
}
