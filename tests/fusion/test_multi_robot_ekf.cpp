#include <catch2/catch.hpp>
#include <random>

#include "fusion/consistency.h"
#include "fusion/multi_robot_ekf.h"
#include "fusion/pose_ekf.h"
#include "sim_helpers.h"

using namespace tether;
using common::Pose2;

namespace {

fusion::OdometryNoise noise() {
  fusion::OdometryNoise n;
  n.forward_per_m = 4e-4;
  n.lateral_per_m = 1e-4;
  n.heading_per_m = 5e-4;
  n.heading_per_rad = 4e-3;
  return n;
}

}  // namespace

TEST_CASE("one-robot joint EKF equals the single-robot EKF with landmark updates",
          "[fusion][multi_robot]") {
  std::mt19937 rng(5);
  testing::OdometrySim sim;
  sim.noise = noise();
  fusion::PoseEkfParams p;
  p.odometry = noise();
  fusion::PoseEkf single(p);
  fusion::MultiRobotEkf joint(1, noise());
  const Eigen::Matrix3d P0 = Eigen::Matrix3d::Identity() * 1e-3;
  single.initialize(0, Pose2(), P0, sim.odom);
  joint.setRobot(0, Pose2(), P0);
  const Eigen::Matrix2d R = Eigen::Vector2d(0.05 * 0.05, 0.03 * 0.03).asDiagonal();
  const Eigen::Vector2d lm(2.0, 3.0);
  for (int k = 0; k < 200; ++k) {
    const Pose2 before = sim.odom;
    sim.advance(rng);
    const int64_t t = (k + 1) * 100000;
    single.addOdometry(t, sim.odom);
    joint.predict(0, before.between(sim.odom));
    if (k % 4 == 0) {
      const Eigen::Vector2d z =
          fusion::predictRangeBearing(sim.truth, lm) + testing::gaussian(rng, R);
      const auto a = single.updateTarget(t, {z.x(), z.y()}, R, lm, Eigen::Matrix2d::Zero());
      const auto b = joint.updateLandmark(0, {z.x(), z.y()}, R, lm, Eigen::Matrix2d::Zero());
      REQUIRE(a.status == b.status);
    }
  }
  CHECK((single.pose().vector() - joint.pose(0).vector()).norm() < 1e-9);
  CHECK((single.covariance() - joint.covariance(0)).norm() < 1e-12);
}

TEST_CASE(
    "cooperative EKF: relative observations localise a robot without landmarks, "
    "consistently",
    "[fusion][multi_robot][nees]") {
  // Robot 0 sees a landmark; robot 1 only sees robot 0 (and is seen by it); robot 2 is alone.
  const int runs = 40, steps = 300;
  std::mt19937 rng(99);
  const Eigen::Matrix2d R = Eigen::Vector2d(0.05 * 0.05, 0.02 * 0.02).asDiagonal();
  const Eigen::Vector2d lm(5.0, 5.0);
  double nees_joint = 0.0, err1 = 0.0, err2 = 0.0;
  for (int r = 0; r < runs; ++r) {
    std::vector<testing::OdometrySim> sims(3);
    fusion::MultiRobotEkf ekf(3, noise());
    const Eigen::Matrix3d P0 = Eigen::Matrix3d::Identity() * 1e-4;
    for (int i = 0; i < 3; ++i) {
      sims[i].noise = noise();
      sims[i].truth = Pose2(0.0, 2.0 * i, 0.0);
      sims[i].step = 37 * i;
      ekf.setRobot(i, Pose2::fromVector(sims[i].truth.vector() + testing::gaussian(rng, P0)), P0);
    }
    for (int k = 0; k < steps; ++k) {
      for (int i = 0; i < 3; ++i) {
        const Pose2 before = sims[i].odom;
        sims[i].advance(rng);
        ekf.predict(i, before.between(sims[i].odom));
      }
      if (k % 3 == 0) {
        const Eigen::Vector2d z =
            fusion::predictRangeBearing(sims[0].truth, lm) + testing::gaussian(rng, R);
        ekf.updateLandmark(0, {z.x(), z.y()}, R, lm, Eigen::Matrix2d::Zero());
      }
      if (k % 3 == 1) {
        const Eigen::Vector2d z =
            fusion::predictRangeBearing(sims[1].truth, sims[0].truth.translation()) +
            testing::gaussian(rng, R);
        ekf.updateRelative(1, 0, {z.x(), z.y()}, R);
      }
      if (k % 3 == 2) {
        const Eigen::Vector2d z =
            fusion::predictRangeBearing(sims[0].truth, sims[1].truth.translation()) +
            testing::gaussian(rng, R);
        ekf.updateRelative(0, 1, {z.x(), z.y()}, R);
      }
    }
    Eigen::VectorXd e(9);
    for (int i = 0; i < 3; ++i) e.segment<3>(3 * i) = common::poseError(ekf.pose(i), sims[i].truth);
    nees_joint += fusion::nees(e, ekf.jointCovariance());
    err1 += e.segment<2>(3).norm() / runs;
    err2 += e.segment<2>(6).norm() / runs;
    CHECK(ekf.covariance(1).trace() < 0.2 * ekf.covariance(2).trace());
  }
  const auto [lo, hi] = fusion::averageNeesBounds(9, runs, 0.99);
  CHECK(nees_joint / runs >= lo);
  CHECK(nees_joint / runs <= hi);
  CHECK(err1 < 0.5 * err2);  // the relatively observed robot drifts far less than the lone one
}

TEST_CASE("cooperative EKF rejects an outlying relative observation", "[fusion][multi_robot]") {
  fusion::MultiRobotEkf ekf(2, noise(), 0.999);
  ekf.setRobot(0, Pose2(0, 0, 0), Eigen::Matrix3d::Identity() * 1e-4);
  ekf.setRobot(1, Pose2(2, 0, 0), Eigen::Matrix3d::Identity() * 1e-4);
  const Eigen::Matrix2d R = Eigen::Vector2d(0.05 * 0.05, 0.02 * 0.02).asDiagonal();
  CHECK(ekf.updateRelative(0, 1, {2.02, 0.01}, R).accepted());
  CHECK(ekf.updateRelative(0, 1, {3.5, 0.8}, R).status == fusion::UpdateResult::Status::kRejected);
  CHECK(ekf.counts(0).rejected == 1);
  CHECK(ekf.totalCounts().accepted == 1);
  CHECK_THROWS(ekf.updateRelative(0, 2, {1.0, 0.0}, R));
}
