// The helix tracker inside the base node (base_robot/base_tracker_node.h): in laser mode it
// takes over while the laser has lost the target, with the camera pointed at the last known
// explorer position, and hands back to the laser when the laser sees the target again.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "base_robot/base_tracker_node.h"
#include "common/angle.h"
#include "sim/laser_model.h"
#include "sim/simulation.h"

using namespace tether;
using base_robot::BaseState;
using base_robot::BaseTrackerNode;
using base_robot::TrackerMethod;
using common::Pose2;
using sim::RobotId;

namespace {

tracker::LaserScan scanOf(const std::vector<float>& r, const sim::LaserParams& lp) {
  return tracker::LaserScan::uniform(r, sim::laserAngleMin(), sim::laserIncrement(lp), lp.range_min,
                                     lp.range_max);
}

common::CameraIntrinsics intrinsicsOf(const sim::CameraModel& m) {
  const auto k = m.intrinsics();
  return {k.fx, k.fy, k.cx, k.cy};
}

}  // namespace

TEST_CASE("base node falls back to the helix tracker while the laser has lost the target",
          "[tracker][helix][base_robot]") {
  sim::Simulation s(sim::loadWorld("two_rooms"));
  const sim::World& w = s.world();
  base_robot::BaseNodeParams p;
  p.start.pose = w.base_start;
  p.start.cov = Eigen::Vector3d(1e-6, 1e-6, 1e-6).asDiagonal();
  p.helix_calibration = tracker::HelixCalibration::load(tracker::HelixCalibration::defaultPath());
  BaseTrackerNode node(p);
  const auto k = intrinsicsOf(w.base_camera);
  std::mt19937_64 rng(4);
  const Pose2 truth = s.truePose(RobotId::kExplorer);
  int laser_valid = 0, helix_valid = 0, requests = 0;
  double worst_helix = 0;
  // Phase 1 (0-1 s): the laser sees the explorer. Phase 2 (1-4 s): the laser's view of it is
  // blocked (scans simulated without it) but the camera still sees it. Phase 3: laser again.
  while (s.time() < 5.0) {
    const auto ev = s.step();
    if (ev.odom_due) node.onOdometry(s.utime(), s.takeOdometry(RobotId::kBase).pose);
    if (!ev.laser_due) continue;
    const bool blocked = s.time() > 1.0 && s.time() < 4.0;
    const auto ranges =
        blocked ? sim::simulateLaserScan(w, s.truePose(RobotId::kBase), {}, w.laser, &rng)
                : s.laserScan();
    const auto rep = node.onLaserScan(s.utime(), scanOf(ranges, w.laser));
    if (rep.valid) {
      CHECK(rep.method == TrackerMethod::kLaser);
      ++laser_valid;
      CHECK_FALSE(blocked);
    }
    if (s.time() < 1.0) CHECK_FALSE(node.helixActive());
    if (const auto q = node.cameraRequest(s.utime())) {
      ++requests;
      CHECK(blocked);
      // Pointed at the last known explorer position.
      const Eigen::Vector2d rel =
          s.truePose(RobotId::kBase).inverseTransformPoint(truth.translation());
      CHECK(std::abs(common::angleDiff(q->pan, std::atan2(rel.y(), rel.x()))) <
            common::deg2rad(2.0));
      s.setPan(q->pan);
      const cv::Mat img = s.renderBaseCamera();
      const auto r = node.onCameraImage(s.utime(), img, k, s.pan(), q->request_id);
      REQUIRE(r);
      CHECK(r->method == TrackerMethod::kHelix);
      if (r->valid) {
        ++helix_valid;
        const Eigen::Vector3d e = common::poseError(r->explorer.pose, truth);
        worst_helix = std::max(worst_helix, e.head<2>().norm());
        CHECK(std::abs(e.z()) < common::deg2rad(3.0));
        CHECK(node.state() == BaseState::kTracking);
      }
    }
  }
  INFO("laser " << laser_valid << " helix " << helix_valid << " requests " << requests);
  CHECK(laser_valid >= 15);  // phases 1 and 3
  CHECK(requests >= 8);      // every 0.2 s of the ~2 s the fallback runs
  CHECK(helix_valid >= requests - 1);
  CHECK(worst_helix < 0.03);
  CHECK_FALSE(node.helixActive());  // the laser has it again
  CHECK(node.state() == BaseState::kTracking);
  CHECK(node.counters().at("helix_detections") == helix_valid);
}

TEST_CASE("base node needs a helix calibration for helix mode", "[tracker][helix][base_robot]") {
  base_robot::BaseNodeParams p;
  p.mode = base_robot::TrackerMode::kHelix;
  CHECK_THROWS_WITH(BaseTrackerNode(p), Catch::Contains("calibration"));
  CHECK(base_robot::trackerModeFromName("both") == base_robot::TrackerMode::kBoth);
  CHECK_THROWS_WITH(base_robot::trackerModeFromName("sonar"), Catch::Contains("sonar"));
}
