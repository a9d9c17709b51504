// The walk's following filter (experiments/experiment_walk_filter.h): fed the fixes the mission
// gets, over the same odometry, it must be the mission's EKF exactly; fed other fixes, it must
// not move the robot's route. A unicycle whose odometry over-reads distance and rotation.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

#include "common/angle.h"
#include "experiments/experiment_walk_filter.h"

using namespace tether;
using common::Pose2;
using common::PoseWithCovariance;
using explorer_robot::FixOutcome;
using explorer_robot::LocalizationWalk;
using explorer_robot::LocalizationWalkParams;

namespace {

struct StopPair {
  explorer_robot::WalkStopRecord mission;
  Pose2 follower;
  Eigen::Matrix3d follower_cov;
  FixOutcome follower_outcome;
};

// Runs a mission over `goals`; at stop k the fix handed to both filters is fixes(k, truth)
// (pose, accepted), and the follower gets `follower_shift` added to its fix's x.
std::vector<StopPair> run(const std::vector<Pose2>& goals,
                          const std::function<std::pair<Pose2, bool>(int, const Pose2&)>& fixes,
                          double follower_shift) {
  const LocalizationWalkParams params;
  const PoseWithCovariance start{Pose2(0.5, 0.5, 0.0), Eigen::Matrix3d::Identity() * 1e-4};
  LocalizationWalk mission(goals, {0.0, common::kPi / 2, common::kPi, -common::kPi / 2}, start,
                           params);
  experiments::FollowingWalkFilter follower(params, start);
  Pose2 truth = start.pose, odom(0.0, 0.0, 0.0);
  int64_t t = 1'000'000;
  const double dt = 0.02;
  mission.addOdometry(t, odom);
  follower.addOdometry(t, odom);
  std::vector<StopPair> stops;
  std::optional<StopPair> pending;
  for (int i = 0; i < 60000 && !mission.done(); ++i) {
    const explorer_robot::WalkOutputs out = mission.step(t);
    if (out.request_image) {
      mission.imageArrived(*out.request_image, t);
      const auto [fix, accepted] = fixes(static_cast<int>(stops.size()), truth);
      const Eigen::Matrix3d cov = Eigen::Vector3d(4e-4, 4e-4, 1e-4).asDiagonal();
      mission.visualFix(t, {fix, cov}, accepted);
      const Pose2 shifted(fix.x + follower_shift, fix.y, fix.theta);
      pending = StopPair{{}, {}, {}, follower.visualFix(t, {shifted, cov}, accepted)};
      pending->follower = follower.ekf().pose();
      pending->follower_cov = follower.ekf().covariance();
    }
    if (out.stop) {
      REQUIRE(pending);
      pending->mission = *out.stop;
      stops.push_back(*pending);
      pending.reset();
    }
    const Pose2 step{out.cmd.v * dt, 0.0, out.cmd.omega * dt};
    truth = truth.compose(step);
    odom = odom.compose({step.x * 1.03, 0.0, step.theta * 1.08});
    t += static_cast<int64_t>(dt * 1e6);
    mission.addOdometry(t, odom);
    follower.addOdometry(t, odom);
  }
  REQUIRE(mission.done());
  return stops;
}

const std::vector<Pose2> kGoals{{0.5, 0.5, 0.0}, {1.0, 0.6, 0.2},  {1.3, 1.1, 1.0},
                                {0.9, 1.4, 2.5}, {0.6, 1.0, -2.0}, {1.2, 0.7, -0.5}};

// Fixes at the truth but for a rejected view at stop 2 and one 60 cm off at stop 3 (gated).
std::pair<Pose2, bool> mixedFixes(int k, const Pose2& truth) {
  if (k == 2) return {Pose2(truth.x + 0.3, truth.y, truth.theta), false};
  if (k == 3) return {Pose2(truth.x + 0.6, truth.y, truth.theta), true};
  return {truth, true};
}

}  // namespace

TEST_CASE("the following filter fed the mission's fixes is the mission's EKF", "[experiment]") {
  const auto stops = run(kGoals, mixedFixes, 0.0);
  REQUIRE(stops.size() == kGoals.size());
  for (size_t k = 0; k < stops.size(); ++k) {
    INFO("stop " << k);
    const auto& s = stops[k];
    CHECK(explorer_robot::fixOutcomeName(s.follower_outcome) ==
          std::string(explorer_robot::fixOutcomeName(s.mission.outcome)));
    CHECK((s.follower.vector() - s.mission.fused.vector()).norm() < 1e-9);
    CHECK((s.follower_cov - s.mission.fused_cov).norm() < 1e-12);
  }
  CHECK(stops[2].mission.outcome == FixOutcome::kRejectedByLocalizer);
  CHECK(stops[3].mission.outcome == FixOutcome::kGated);
  CHECK(stops[4].mission.outcome == FixOutcome::kUsed);
}

TEST_CASE("the following filter takes its own fixes and leaves the route alone", "[experiment]") {
  const auto same = run(kGoals, mixedFixes, 0.0);
  // Fixes 4 cm off in x for the follower: its estimate moves towards them, more with every
  // fix it takes; the mission's not at all.
  const auto shifted = run(kGoals, mixedFixes, 0.04);
  REQUIRE(shifted.size() == same.size());
  double last_dx = 0.0;
  for (size_t k = 0; k < same.size(); ++k) {
    INFO("stop " << k);
    CHECK((shifted[k].mission.fused.vector() - same[k].mission.fused.vector()).norm() < 1e-9);
    const double dx = shifted[k].follower.x - same[k].follower.x;
    CHECK(dx < 0.04);
    if (shifted[k].follower_outcome == FixOutcome::kUsed) {
      CHECK(dx > last_dx);
      last_dx = dx;
    }
  }
  CHECK(last_dx > 0.015);
}
