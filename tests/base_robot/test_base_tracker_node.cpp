// BaseTrackerNode closed-loop with the simulator library (no LCM): tracking a still explorer,
// and a relocation where the base drives to a new station on odometry and re-estimates its
// own pose from the explorer with the inverse of eq. 1.1.
#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <cmath>

#include "base_robot/base_tracker_node.h"
#include "common/angle.h"
#include "sim/simulation.h"

using namespace tether;
using base_robot::BaseState;
using base_robot::BaseTrackerNode;
using common::Pose2;
using sim::RobotId;

namespace {

tracker::LaserScan scanOf(const std::vector<float>& r, const sim::LaserParams& lp) {
  return tracker::LaserScan::uniform(r, sim::laserAngleMin(), sim::laserIncrement(lp), lp.range_min,
                                     lp.range_max);
}

double mahalanobis(const Eigen::Vector3d& e, const Eigen::Matrix3d& cov) {
  return std::sqrt(e.dot(cov.inverse() * e));
}

}  // namespace

TEST_CASE("base node tracks a still explorer: eq. 1.1 pose matches the truth", "[base_robot]") {
  sim::Simulation s(sim::loadWorld("two_rooms"));
  base_robot::BaseNodeParams p;
  p.start.pose = s.world().base_start;
  p.start.cov = Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal();
  BaseTrackerNode node(p);
  int valid = 0, scans = 0;
  double worst_pos = 0, worst_head = 0;
  while (s.time() < 3.0) {
    const auto ev = s.step();
    if (ev.odom_due) node.onOdometry(s.utime(), s.takeOdometry(RobotId::kBase).pose);
    if (!ev.laser_due) continue;
    const auto rep = node.onLaserScan(s.utime(), scanOf(s.laserScan(), s.world().laser));
    ++scans;
    if (!rep.valid) continue;
    ++valid;
    const Pose2 truth = s.truePose(RobotId::kExplorer);
    const Eigen::Vector3d e = common::poseError(rep.explorer.pose, truth);
    worst_pos = std::max(worst_pos, e.head<2>().norm());
    worst_head = std::max(worst_head, std::abs(e.z()));
    CHECK(rep.base.pose.x == Approx(p.start.pose.x));
    CHECK(rep.explorer.cov(0, 0) > 0.0);
  }
  INFO("valid " << valid << "/" << scans);
  CHECK(scans >= 29);
  CHECK(valid == scans);
  CHECK(worst_pos < 0.01);
  CHECK(worst_head < common::deg2rad(1.0));
  CHECK(node.state() == BaseState::kTracking);
  CHECK(node.counters().at("detections") == valid);
}

TEST_CASE("base node relocates on request and re-estimates its pose from the explorer",
          "[base_robot]") {
  sim::Simulation s(sim::loadWorld("two_rooms"));
  const auto& rooms = s.world().rooms;
  REQUIRE(rooms.size() >= 2);
  base_robot::BaseNodeParams p;
  p.start.pose = s.world().base_start;
  const double s0 = 0.005, t0 = common::deg2rad(0.3);
  p.start.cov = Eigen::Vector3d(s0 * s0, s0 * s0, t0 * t0).asDiagonal();
  p.site = {{"room1", rooms[0].base_station, {}}, {"room2", rooms[1].base_station, {}}};
  BaseTrackerNode node(p);
  // The explorer stands still; its fused pose (what tether-explorer would publish) is the
  // truth with 1 cm / 0.5° uncertainty and a small error inside it.
  const Pose2 ex_truth = s.truePose(RobotId::kExplorer);
  common::PoseWithCovariance ex;
  ex.pose = Pose2(ex_truth.x + 0.004, ex_truth.y - 0.003, ex_truth.theta + common::deg2rad(0.2));
  ex.cov = Eigen::Vector3d(1e-4, 1e-4, std::pow(common::deg2rad(0.5), 2)).asDiagonal();
  using Kind = common::ExplorerRequest::Kind;
  // Before the leg is reported done the next station is not announced; after, the site's.
  auto a = node.announcement(s.utime());
  REQUIRE(a);
  CHECK(a->station == 0);
  CHECK(a->next_station == common::BaseAnnouncement::kNextUnknown);
  CHECK_FALSE(node.onExplorerRequest({s.utime(), Kind::kLegDone, 0, {}}));
  a = node.announcement(s.utime());
  REQUIRE(a);
  CHECK(a->next_station == 1);
  CHECK(a->next_pose.x == Approx(rooms[1].base_station.x));
  CHECK_FALSE(node.onExplorerRequest({s.utime(), Kind::kMoveTo, 0, rooms[0].base_station}));
  CHECK_FALSE(node.onExplorerRequest({s.utime(), Kind::kMoveTo, 7, rooms[1].base_station}));
  CHECK(node.counters().at("rejected_request_no_station") == 1);
  REQUIRE(node.onExplorerRequest({s.utime(), Kind::kMoveTo, 1, rooms[1].base_station}));
  CHECK(node.state() == BaseState::kRelocating);
  a = node.announcement(s.utime());
  REQUIRE(a);
  CHECK(a->state == BaseState::kRelocating);
  CHECK(a->station == 1);
  bool saw_relocating_report = false;
  while (s.time() < 60.0 && !(node.state() == BaseState::kTracking && node.station() == 1)) {
    const auto ev = s.step();
    if (ev.odom_due) {
      const auto cmd = node.onOdometry(s.utime(), s.takeOdometry(RobotId::kBase).pose);
      if (cmd) {
        if (cmd->stop) {
          s.stop(RobotId::kBase);
        } else {
          s.command(RobotId::kBase, {cmd->v, cmd->omega});
        }
      }
      node.onExplorerPose(s.utime(), ex);
    }
    if (ev.laser_due) {
      const auto rep = node.onLaserScan(s.utime(), scanOf(s.laserScan(), s.world().laser));
      if (node.state() == BaseState::kRelocating && rep.reason == "relocating") {
        saw_relocating_report = true;
      }
    }
  }
  REQUIRE(node.state() == BaseState::kTracking);
  CHECK(node.station() == 1);
  CHECK(saw_relocating_report);
  CHECK(node.counters().at("relocations") == 1);
  const Pose2 base_truth = s.truePose(RobotId::kBase);
  // It drove to the station (on odometry: within a few centimetres) ...
  CHECK((base_truth.translation() - rooms[1].base_station.translation()).norm() < 0.15);
  // ... and its re-estimated pose matches the truth within the propagated covariance, which
  // has grown beyond the start covariance (paper 1.7).
  const auto& est = node.basePose();
  const Eigen::Vector3d e = common::poseError(est.pose, base_truth);
  INFO("error " << e.transpose() << " sd " << est.cov.diagonal().cwiseSqrt().transpose());
  CHECK(mahalanobis(e, est.cov) < 3.5);
  CHECK(e.head<2>().norm() < 0.05);
  CHECK(est.cov(0, 0) + est.cov(1, 1) > p.start.cov(0, 0) + p.start.cov(1, 1));
  CHECK(est.cov(2, 2) > p.start.cov(2, 2));
  // Tracking from the new station: the explorer's pose by eq. 1.1 again matches the truth.
  int valid = 0;
  const double until = s.time() + 1.0;
  while (s.time() < until) {
    const auto ev = s.step();
    if (!ev.laser_due) continue;
    const auto rep = node.onLaserScan(s.utime(), scanOf(s.laserScan(), s.world().laser));
    if (!rep.valid) continue;
    ++valid;
    const Eigen::Vector3d ee = common::poseError(rep.explorer.pose, ex_truth);
    CHECK(mahalanobis(ee, rep.explorer.cov) < 4.0);
  }
  CHECK(valid >= 9);
}

TEST_CASE("base node replays deterministically from message time alone", "[base_robot]") {
  // Two nodes fed the same messages produce identical reports.
  sim::Simulation s(sim::loadWorld("two_rooms"));
  base_robot::BaseNodeParams p;
  p.start.pose = s.world().base_start;
  BaseTrackerNode a(p), b(p);
  int compared = 0;
  while (s.time() < 1.5) {
    const auto ev = s.step();
    if (!ev.laser_due) continue;
    const auto scan = scanOf(s.laserScan(), s.world().laser);
    const auto ra = a.onLaserScan(s.utime(), scan), rb = b.onLaserScan(s.utime(), scan);
    REQUIRE(ra.valid == rb.valid);
    if (ra.valid) {
      CHECK(ra.detection.triplet.rho == rb.detection.triplet.rho);
      CHECK(ra.detection.triplet.theta == rb.detection.triplet.theta);
      CHECK(ra.detection.used_beams == rb.detection.used_beams);
      ++compared;
    }
  }
  CHECK(compared >= 10);
}
