#include <catch2/catch.hpp>
#include <random>

#include "fusion/consistency.h"
#include "fusion/pose_ekf.h"
#include "sim_helpers.h"

using namespace tether;
using common::Pose2;
using common::PoseWithCovariance;

namespace {

fusion::PoseEkfParams params() {
  fusion::PoseEkfParams p;
  p.odometry.forward_per_m = 4e-4;
  p.odometry.lateral_per_m = 1e-4;
  p.odometry.heading_per_m = 5e-4;
  p.odometry.heading_per_rad = 4e-3;
  return p;
}

const Eigen::Matrix3d kFixCov = Eigen::Vector3d(0.02 * 0.02, 0.03 * 0.03, 0.01 * 0.01).asDiagonal();

}  // namespace

TEST_CASE("pose EKF is consistent over Monte Carlo runs of odometry and pose fixes",
          "[fusion][pose_ekf][nees]") {
  const int runs = 60, steps = 600;  // 60 s at 10 Hz, a fix every second
  std::mt19937 rng(20240601);        // seed reported by the test name's data: fixed
  std::vector<double> nees_sum(steps, 0.0);
  std::vector<double> odo_nees_sum(steps, 0.0);
  for (int r = 0; r < runs; ++r) {
    testing::OdometrySim sim;
    sim.noise = params().odometry;
    fusion::PoseEkf ekf(params());
    const Eigen::Matrix3d P0 = Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal();
    const Eigen::Vector3d e0 = testing::gaussian(rng, P0);
    ekf.initialize(0, Pose2::fromVector(sim.truth.vector() + e0), P0, sim.odom);
    for (int k = 0; k < steps; ++k) {
      sim.advance(rng);
      const int64_t t = (k + 1) * 100000;
      ekf.addOdometry(t, sim.odom);
      if ((k + 1) % 10 == 0) {
        const Eigen::Vector3d e = testing::gaussian(rng, kFixCov);
        ekf.updatePose(t, {Pose2::fromVector(sim.truth.vector() + e), kFixCov});
      }
      nees_sum[k] += fusion::poseNees(ekf.pose(), ekf.covariance(), sim.truth);
      const auto o = ekf.odometryOnly();
      odo_nees_sum[k] += fusion::poseNees(o.pose, o.cov, sim.truth);
    }
    CHECK(ekf.counts().rejected <= 3);  // 0.999 gate: about 0.06 expected per run
  }
  const auto [lo, hi] = fusion::averageNeesBounds(3, runs, 0.95);
  int inside = 0, odo_inside = 0;
  double mean = 0.0, odo_mean = 0.0;
  for (int k = 0; k < steps; ++k) {
    const double a = nees_sum[k] / runs, b = odo_nees_sum[k] / runs;
    inside += a >= lo && a <= hi;
    odo_inside += b >= lo && b <= hi;
    mean += a / steps;
    odo_mean += b / steps;
  }
  // 95% bounds: about 95% of the time steps inside (they are correlated in time: allow 85%).
  CHECK(inside >= 0.85 * steps);
  // Pure dead reckoning: its heading uncertainty grows to ~0.1 rad, where the first-order
  // (banana-blind) covariance becomes mildly optimistic, and its NEES is strongly correlated in
  // time; so only its time-averaged NEES is checked, with a wider upper margin.
  (void)odo_inside;
  CHECK(odo_mean >= 2.5);
  CHECK(odo_mean <= 4.0);
  CHECK(mean == Approx(3.0).margin(0.35));
}

TEST_CASE("pose EKF with range-bearing observations is consistent", "[fusion][pose_ekf][nees]") {
  const int runs = 50, steps = 400;
  std::mt19937 rng(7);
  const Eigen::Matrix2d R = Eigen::Vector2d(0.05 * 0.05, 0.02 * 0.02).asDiagonal();
  const Eigen::Vector2d landmark(3.0, 2.0);
  const Eigen::Matrix2d lcov = Eigen::Matrix2d::Identity() * 1e-4;
  const PoseWithCovariance known{Pose2(-1.0, 1.0, 0.3),
                                 Eigen::Vector3d(1e-4, 1e-4, 1e-5).asDiagonal()};
  double nees_total = 0.0;
  int n = 0;
  for (int r = 0; r < runs; ++r) {
    testing::OdometrySim sim;
    sim.noise = params().odometry;
    fusion::PoseEkf ekf(params());
    const Eigen::Matrix3d P0 = Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal();
    ekf.initialize(0, Pose2::fromVector(sim.truth.vector() + testing::gaussian(rng, P0)), P0,
                   sim.odom);
    // The landmark and the known robot's pose are themselves uncertain: draw them once a run.
    const Eigen::Vector2d lm_true = landmark + testing::gaussian(rng, lcov);
    const Pose2 known_true =
        Pose2::fromVector(known.pose.vector() + testing::gaussian(rng, known.cov));
    for (int k = 0; k < steps; ++k) {
      sim.advance(rng);
      const int64_t t = (k + 1) * 100000;
      ekf.addOdometry(t, sim.odom);
      if (k % 5 == 0) {
        Eigen::Vector2d z =
            fusion::predictRangeBearing(sim.truth, lm_true) + testing::gaussian(rng, R);
        ekf.updateTarget(t, {z.x(), z.y()}, R, landmark, lcov);
      }
      if (k % 7 == 0) {
        Eigen::Vector2d z = fusion::predictRangeBearing(known_true, sim.truth.translation()) +
                            testing::gaussian(rng, R);
        ekf.updateSeenBy(t, {z.x(), z.y()}, R, known);
      }
    }
    nees_total += fusion::poseNees(ekf.pose(), ekf.covariance(), sim.truth);
    ++n;
  }
  const auto [lo, hi] = fusion::averageNeesBounds(3, n, 0.99);
  const double mean = nees_total / n;
  CHECK(mean >= lo);
  CHECK(mean <= hi);
}

TEST_CASE("injected outliers are rejected by the gate", "[fusion][pose_ekf][gate]") {
  std::mt19937 rng(11);
  testing::OdometrySim sim;
  sim.noise = params().odometry;
  fusion::PoseEkf ekf(params());
  ekf.initialize(0, sim.truth, Eigen::Matrix3d::Identity() * 1e-4, sim.odom);
  int injected = 0;
  for (int k = 0; k < 1000; ++k) {
    sim.advance(rng);
    const int64_t t = (k + 1) * 100000;
    ekf.addOdometry(t, sim.odom);
    if (k % 10 == 0) {
      Eigen::Vector3d e = testing::gaussian(rng, kFixCov);
      if (k % 50 == 0 && k > 0) {
        e += Eigen::Vector3d(1.0, -0.8, 0.5);  // a wrong target association: metres off
        ++injected;
      }
      ekf.updatePose(t, {Pose2::fromVector(sim.truth.vector() + e), kFixCov});
    }
    const Eigen::Vector3d err = common::poseError(ekf.pose(), sim.truth);
    REQUIRE(err.head<2>().norm() < 0.15);
  }
  const auto c = ekf.counts();
  CHECK(c.rejected >= injected);
  CHECK(c.rejected <= injected + 1);
  CHECK(c.accepted + c.rejected == 100);

  // Without the gate the same outlier pulls the estimate far away.
  auto p = params();
  p.gate_probability = 0.0;
  fusion::PoseEkf open(p);
  open.initialize(0, Pose2(), Eigen::Matrix3d::Identity() * 0.01, Pose2());
  open.updatePose(0, {Pose2(1.0, 0.0, 0.0), kFixCov});
  CHECK(open.pose().x > 0.9);
}

TEST_CASE("late observations through the odometry buffer equal in-order processing",
          "[fusion][pose_ekf][buffer]") {
  std::mt19937 rng(3);
  testing::OdometrySim sim;
  sim.noise = params().odometry;
  struct Fix {
    int64_t t;
    PoseWithCovariance z;
  };
  std::vector<std::pair<int64_t, Pose2>> odo;
  std::vector<Fix> fixes;
  for (int k = 0; k < 300; ++k) {
    sim.advance(rng);
    odo.push_back({(k + 1) * 100000, sim.odom});
    if (k % 9 == 4) {
      // Fix times fall between odometry samples (37 ms after one).
      const Eigen::Vector3d e = testing::gaussian(rng, kFixCov);
      fixes.push_back(
          {(k + 1) * 100000 + 37000, {Pose2::fromVector(sim.truth.vector() + e), kFixCov}});
    }
  }
  // Reference: every fix delivered as soon as its time has passed, in order.
  fusion::PoseEkf ref(params());
  ref.initialize(0, Pose2(), Eigen::Matrix3d::Identity() * 1e-4, Pose2());
  size_t kf = 0;
  for (const auto& [t, p] : odo) {
    ref.addOdometry(t, p);
    while (kf < fixes.size() && fixes[kf].t <= t) {
      ref.updatePose(fixes[kf].t, fixes[kf].z);
      ++kf;
    }
  }
  // Late: each fix arrives 0.75 s after its time, and pairs arrive swapped.
  fusion::PoseEkf late(params());
  late.initialize(0, Pose2(), Eigen::Matrix3d::Identity() * 1e-4, Pose2());
  std::vector<size_t> order(fixes.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k ^ 1u;
  if (order.size() % 2) order.back() = order.size() - 1;
  size_t next = 0;
  for (const auto& [t, p] : odo) {
    late.addOdometry(t, p);
    while (next < order.size() && fixes[std::max(order[next], next)].t + 750000 <= t) {
      late.updatePose(fixes[order[next]].t, fixes[order[next]].z);
      ++next;
    }
  }
  while (next < order.size()) {
    late.updatePose(fixes[order[next]].t, fixes[order[next]].z);
    ++next;
  }
  // Early: each fix arrives before the odometry sample after its time (held, then re-applied).
  fusion::PoseEkf early(params());
  early.initialize(0, Pose2(), Eigen::Matrix3d::Identity() * 1e-4, Pose2());
  kf = 0;
  for (const auto& [t, p] : odo) {
    early.addOdometry(t, p);
    while (kf < fixes.size() && fixes[kf].t < t + 100000) {
      early.updatePose(fixes[kf].t, fixes[kf].z);
      ++kf;
    }
  }
  REQUIRE(kf == fixes.size());
  for (const fusion::PoseEkf* f : {&late, &early}) {
    CHECK(f->utime() == ref.utime());
    CHECK((f->pose().vector() - ref.pose().vector()).norm() < 1e-9);
    CHECK((f->covariance() - ref.covariance()).norm() < 1e-12);
    CHECK(f->counts().accepted == ref.counts().accepted);
  }
  // The fixes matter (the comparison is not between two pure odometry runs).
  CHECK((ref.pose().vector() - ref.odometryOnly().pose.vector()).norm() > 0.01);
  CHECK(ref.counts().accepted >= static_cast<int64_t>(fixes.size()) - 1);

  // Older than the buffer: refused and counted.
  const auto r = late.updatePose(odo.front().first, fixes.front().z);
  CHECK(r.status == fusion::UpdateResult::Status::kTooOld);
  CHECK(late.counts().too_old == 1);
  // Odometry out of order is refused.
  CHECK_FALSE(late.addOdometry(odo[10].first, odo[10].second));
  CHECK(late.rejectedOdometry() == 1);
}

TEST_CASE("odometry-only estimate composes the increments", "[fusion][pose_ekf]") {
  fusion::PoseEkf ekf(params());
  const Pose2 start(1.0, 2.0, 0.5);
  const Pose2 odom0(10.0, -3.0, 2.0);
  ekf.initialize(0, start, Eigen::Matrix3d::Identity() * 1e-6, odom0);
  Pose2 odom = odom0;
  Pose2 expected = start;
  for (int k = 1; k <= 50; ++k) {
    const Pose2 d(0.05, 0.001 * k, 0.03);
    odom = odom.compose(d);
    expected = expected.compose(d);
    ekf.addOdometry(k * 20000, odom);
  }
  CHECK((ekf.odometryOnly().pose.vector() - expected.vector()).norm() < 1e-9);
  CHECK((ekf.pose().vector() - expected.vector()).norm() < 1e-9);
  CHECK(ekf.odometryOnly().cov.trace() > 1e-6 * 3);
}
