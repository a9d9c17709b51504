#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/angle.h"
#include "common/tracker_relation.h"
#include "tests/numeric_jacobian.h"
#include "tests/tracker/synthetic_scan.h"
#include "tracker/laser_target_tracker.h"
#include "tracker/three_plane_model.h"

using namespace tether;
using common::deg2rad;
using common::kPi;
using common::Pose2;
using testing::ScanScene;
using testing::scanScene;
using tracker::LaserPrediction;
using tracker::LaserTargetTracker;

namespace {

// A target at range rho, bearing phi from the laser, with relative heading theta.
Pose2 targetAt(double rho, double phi, double theta) {
  return {rho * std::cos(phi), rho * std::sin(phi), theta};
}

struct Errors {
  double pos = 0, head = 0;
};
Errors errorsOf(const tracker::TrackerDetection& d, const Pose2& truth) {
  return {(d.target.translation() - truth.translation()).norm(),
          std::abs(common::angleDiff(d.target.theta, truth.theta))};
}

}  // namespace

TEST_CASE("range Jacobian of the three-plane model matches numerical derivatives",
          "[laser_tracker]") {
  const tracker::ThreePlaneModel m;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const Pose2 p(4.0 + u(rng), 1.0 + u(rng), 10 * u(rng));
    const double beam = std::atan2(p.y, p.x) + 0.1 * u(rng);
    const auto hit = m.rayCast(p, beam);
    if (!hit || hit->s < 0.02 || hit->s > 0.23 || hit->incidence_cos < 0.2) continue;
    const int fin = hit->fin;
    auto f = [&](const Eigen::VectorXd& x) {
      // Range along the beam to fin `fin`'s line (the same fin for small steps).
      const Pose2 q(x(0), x(1), x(2));
      const double a = q.theta + m.target().fin_angles[fin];
      const Eigen::Vector2d b(std::cos(beam), std::sin(beam)), uu(std::cos(a), std::sin(a));
      const double d = b.x() * uu.y() - b.y() * uu.x();
      Eigen::VectorXd r(1);
      r(0) = (q.x * uu.y() - q.y * uu.x()) / d;
      return r;
    };
    const Eigen::MatrixXd Jn = testing::numericJacobian(f, p.vector());
    const Eigen::RowVector3d Ja = m.rangeJacobian(p, beam, fin);
    CHECK((Jn.row(0) - Ja).norm() < 1e-5 * (1.0 + Ja.norm()));
    CHECK(f(p.vector())(0) == Approx(hit->range).epsilon(1e-9));
    ++checked;
  }
  CHECK(checked > 50);
}

TEST_CASE("laser tracker finds the target at every range and heading, accurately",
          "[laser_tracker]") {
  const LaserTargetTracker tracker;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ub(-kPi, kPi);
  int cases = 0, found = 0;
  double se_pos = 0, se_head = 0, worst_pos = 0, worst_head = 0;
  for (double rho : {1.0, 2.5, 4.0, 6.0, 8.0, 10.0, 12.0 - 0.3}) {
    for (int h = 0; h < 36; ++h) {
      const Pose2 truth = targetAt(rho, ub(rng), deg2rad(10.0 * h + 3.0));
      ScanScene scene;
      scene.addTarget(truth);
      const auto scan = scanScene(scene, &rng);
      const auto res = tracker.detect(scan);
      ++cases;
      if (!res) {
        INFO("rho " << rho << " heading " << 10 * h + 3 << " reason " << res.reason);
        CHECK(rho > 9.0);  // only far, grazing views may be missed
        continue;
      }
      ++found;
      const Errors e = errorsOf(*res.detection, truth);
      INFO("rho " << rho << " heading " << 10 * h + 3);
      CHECK(e.pos < 0.012);
      CHECK(e.head < deg2rad(2.0));
      se_pos += e.pos * e.pos;
      se_head += e.head * e.head;
      worst_pos = std::max(worst_pos, e.pos);
      worst_head = std::max(worst_head, e.head);
    }
  }
  const double rms_pos = std::sqrt(se_pos / found), rms_head = std::sqrt(se_head / found);
  WARN("detected " << found << "/" << cases << " rms " << rms_pos * 100 << " cm "
                   << common::rad2deg(rms_head) << " deg, worst " << worst_pos * 100 << " cm "
                   << common::rad2deg(worst_head) << " deg");
  CHECK(found >= 0.98 * cases);
  CHECK(rms_pos < 0.003);
  CHECK(rms_head < deg2rad(0.5));
}

TEST_CASE("laser tracker triplet follows eq. 1.1 definitions", "[laser_tracker]") {
  // The laser's frame is the base's: a target 3 m to the left, facing back towards the base.
  const LaserTargetTracker tracker;
  ScanScene scene;
  const Pose2 truth(0.0, 3.0, -kPi / 2);
  scene.addTarget(truth);
  const auto res = tracker.detect(scanScene(scene, nullptr));
  REQUIRE(res);
  const auto& t = res.detection->triplet;
  CHECK(t.rho == Approx(3.0).margin(1e-3));
  CHECK(t.phi == Approx(kPi / 2).margin(1e-3));
  CHECK(t.theta == Approx(-kPi / 2).margin(1e-3));
  // Base at (1, 2, π/2): the explorer pose of eq. 1.1 is the target rotated into the world.
  const Pose2 base(1, 2, kPi / 2);
  const Pose2 m = common::explorerFromBase(base, t);
  const Pose2 expect = base.compose(truth);
  CHECK(m.x == Approx(expect.x).margin(2e-3));
  CHECK(m.y == Approx(expect.y).margin(2e-3));
  CHECK(std::abs(common::angleDiff(m.theta, expect.theta)) < 1e-3);
  CHECK(res.detection->used_beams.size() >= 20);
}

TEST_CASE("laser tracker covariance matches its errors", "[laser_tracker]") {
  const LaserTargetTracker tracker;
  std::mt19937_64 rng(21);
  double nees = 0;
  int n = 0;
  for (double rho : {3.0, 7.0}) {
    for (int k = 0; k < 60; ++k) {
      const Pose2 truth = targetAt(rho, 0.4, deg2rad(40.0 + 0.5 * k));
      ScanScene scene;
      scene.addTarget(truth);
      const auto res = tracker.detect(scanScene(scene, &rng));
      REQUIRE(res);
      Eigen::Vector3d e = common::poseError(res.detection->target, truth);
      nees += e.dot(res.detection->target_cov.inverse() * e);
      ++n;
      // The triplet covariance is the same uncertainty in [ρ φ θ].
      const Eigen::Vector3d et(res.detection->triplet.rho - rho,
                               common::angleDiff(res.detection->triplet.phi, 0.4),
                               common::angleDiff(res.detection->triplet.theta, truth.theta));
      CHECK(et.dot(res.detection->cov.inverse() * et) ==
            Approx(e.dot(res.detection->target_cov.inverse() * e)).epsilon(0.05).margin(0.2));
    }
  }
  const double mean = nees / n;  // 3 for a consistent estimator
  INFO("mean NEES " << mean);
  CHECK(mean > 1.5);
  CHECK(mean < 6.0);
}

TEST_CASE("laser tracker gating: only near the prediction, same answer as whole-scan search",
          "[laser_tracker]") {
  const LaserTargetTracker tracker;
  std::mt19937_64 rng(3);
  ScanScene scene;
  const Pose2 a = targetAt(4.0, 0.5, 1.0);
  scene.addTarget(a);
  scene.addWall({-6, -5}, {6, -5});
  scene.addWall({6, -5}, {6, 5});
  const auto scan = scanScene(scene, &rng);
  const auto whole = tracker.detect(scan);
  REQUIRE(whole);
  const auto gated =
      tracker.detect(scan, LaserPrediction{a.translation() + Eigen::Vector2d(0.2, -0.1), 0.5});
  REQUIRE(gated);
  CHECK((gated.detection->target.translation() - whole.detection->target.translation()).norm() <
        1e-6);
  // A prediction elsewhere finds nothing, rather than something wrong.
  const auto away = tracker.detect(scan, LaserPrediction{Eigen::Vector2d(-3, 2), 0.5});
  CHECK_FALSE(away);
}

TEST_CASE("laser tracker with one fin visible reports no detection", "[laser_tracker]") {
  // A box hides the target but for one fin. One fin fixes neither the centre along it nor
  // which fin it is: the tracker must say "not found" (reason one_fin or no_fin_pair) even
  // when told where to look.
  const LaserTargetTracker tracker;
  std::mt19937_64 rng(8);
  const Pose2 truth(4.0, 0.0, deg2rad(130.0));  // viewer in the fin-0/fin-1 wedge... see below
  ScanScene scene;
  // Keep only fin 0 (pointing at 130° in the sensor frame, i.e. towards the laser's left).
  const common::ThreePlaneTarget tgt;
  scene.segments.emplace_back(truth.translation(), tgt.finTip(truth, 0));
  const auto scan = scanScene(scene, &rng);
  const auto res = tracker.detect(scan);
  CHECK_FALSE(res);
  const auto gated = tracker.detect(scan, LaserPrediction{truth.translation(), 0.5});
  CHECK_FALSE(gated);
  INFO("reason " << gated.reason);
  CHECK((gated.reason == "no_fin_pair" || gated.reason == "one_fin"));
  // The real target with an occluder in front of two of its fins: also no detection.
  ScanScene occluded;
  occluded.addTarget(truth);
  occluded.addBox({3.3, -0.12}, 0.1, 0.3);
  const auto res2 = tracker.detect(scanScene(occluded, &rng));
  INFO("occluded reason " << res2.reason);
  CHECK_FALSE(res2);
}

TEST_CASE("laser tracker finds the target beside clutter: a wall corner and a box",
          "[laser_tracker]") {
  const LaserTargetTracker tracker;
  std::mt19937_64 rng(4);
  int tried = 0;
  for (int h = 0; h < 12; ++h) {
    const Pose2 truth(3.0, 1.0, deg2rad(30.0 * h + 7));
    ScanScene scene;
    scene.addTarget(truth);
    // A room corner 40 cm behind and beside the target, a box 15 cm from a fin tip's circle.
    scene.addWall({3.65, -3.0}, {3.65, 1.65});
    scene.addWall({3.65, 1.65}, {-2.0, 1.65});
    scene.addBox({2.9, 0.45}, 0.3, 0.2);
    const auto res = tracker.detect(scanScene(scene, &rng));
    ++tried;
    INFO("heading " << 30 * h + 7 << " reason " << res.reason);
    REQUIRE(res);
    const Errors e = errorsOf(*res.detection, truth);
    CHECK(e.pos < 0.005);
    CHECK(e.head < deg2rad(1.0));
  }
  CHECK(tried == 12);
}

TEST_CASE("laser tracker rejects fin-like structures at wrong angles or lengths",
          "[laser_tracker]") {
  const LaserTargetTracker tracker;
  std::mt19937_64 rng(9);
  auto vee = [](ScanScene* s, Eigen::Vector2d apex, double dir, double angle, double len) {
    s->addWall(apex, apex + len * Eigen::Vector2d(std::cos(dir), std::sin(dir)));
    s->addWall(apex, apex + len * Eigen::Vector2d(std::cos(dir + angle), std::sin(dir + angle)));
  };
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector2d apex(3.0 + 0.3 * k, -1.0 + 0.25 * k);
    const double facing = std::atan2(-apex.y(), -apex.x());  // towards the laser
    SECTION("angle 90 and 160 degrees") {
      for (double ang : {90.0, 160.0, 80.0}) {
        ScanScene s;
        vee(&s, apex, facing - deg2rad(ang / 2), deg2rad(ang), 0.25);
        CHECK_FALSE(tracker.detect(scanScene(s, &rng)));
      }
    }
    SECTION("right angles but segments 45 cm long") {
      for (double ang : {100.0, 120.0, 140.0}) {
        ScanScene s;
        vee(&s, apex, facing - deg2rad(ang / 2), deg2rad(ang), 0.45);
        CHECK_FALSE(tracker.detect(scanScene(s, &rng)));
      }
    }
    SECTION("right angle and length, but the surface continues past the tip") {
      ScanScene s;
      const double ang = deg2rad(120.0), d0 = facing - ang / 2;
      vee(&s, apex, d0, ang, 0.25);
      const Eigen::Vector2d tip = apex + 0.25 * Eigen::Vector2d(std::cos(d0), std::sin(d0));
      // A wall going on sideways from one tip, across the line of sight, and one bending back
      // towards the laser from the other tip.
      s.addWall(
          tip, tip + 0.6 * Eigen::Vector2d(std::cos(facing - kPi / 2), std::sin(facing - kPi / 2)));
      const auto r = tracker.detect(scanScene(s, &rng));
      INFO("reason " << r.reason);
      CHECK_FALSE(r);
    }
    SECTION("a real target pair but with something in front of the fins") {
      ScanScene s;
      const Pose2 truth(apex.x(), apex.y(), facing - 0.87);
      s.addTarget(truth);
      s.addWall(apex + Eigen::Vector2d(std::cos(facing), std::sin(facing)) * 0.12 +
                    Eigen::Vector2d(-std::sin(facing), std::cos(facing)) * 0.03,
                apex + Eigen::Vector2d(std::cos(facing), std::sin(facing)) * 0.12 +
                    Eigen::Vector2d(-std::sin(facing), std::cos(facing)) * 0.09);
      const auto r = tracker.detect(scanScene(s, &rng));
      INFO("reason " << r.reason);
      CHECK_FALSE(r);
    }
  }
}

TEST_CASE("laser tracker works at other angular resolutions", "[laser_tracker]") {
  // 361 beams over 180° (0.5°, a SICK LMS as in the CARMEN logs) and 720 over 360°.
  const LaserTargetTracker tracker;
  std::mt19937_64 rng(12);
  for (int h = 0; h < 8; ++h) {
    const Pose2 truth = targetAt(1.5, 0.3, deg2rad(45.0 * h + 20));
    ScanScene scene;
    scene.addTarget(truth);
    const auto half = scanScene(scene, &rng, 361, 0.003, -kPi / 2, kPi + kPi / 360);
    const auto r1 = tracker.detect(half);
    INFO("heading " << 45 * h + 20 << " reason " << r1.reason);
    REQUIRE(r1);
    CHECK(errorsOf(*r1.detection, truth).pos < 0.01);
    const auto full = scanScene(scene, &rng, 720);
    const auto r2 = tracker.detect(full);
    INFO("720 beams reason " << r2.reason);
    REQUIRE(r2);
    CHECK(errorsOf(*r2.detection, truth).head < deg2rad(3.0));
  }
}

TEST_CASE("laser tracker handles empty and degenerate scans", "[laser_tracker]") {
  const LaserTargetTracker tracker;
  auto empty =
      tracker::LaserScan::uniform(std::vector<float>(4096, 0.0f), -kPi, 2 * kPi / 4096, 0.05, 12);
  CHECK(tracker.detect(empty).reason == "no_points");
  CHECK_THROWS_AS(tracker::LaserScan::uniform({1.0f}, 0.0, 0.0, 0.0, 10.0), std::invalid_argument);
  tracker::LaserScan bad;
  bad.ranges = {1, 2};
  bad.angles = {0.1, 0.0};
  CHECK_THROWS_AS(bad.check(), std::invalid_argument);
}
