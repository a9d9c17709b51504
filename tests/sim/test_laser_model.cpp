#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/angle.h"
#include "common/target_geometry.h"
#include "sim/geometry2d.h"
#include "sim/laser_model.h"
#include "sim/world.h"

using tether::common::deg2rad;
using tether::common::kPi;
using tether::common::Pose2;
using namespace tether::sim;

namespace {

// An empty square room of side 2*half centred on the origin, walls plain.
World squareRoom(double half) {
  const std::string h = std::to_string(half);
  const std::string yaml =
      "walls:\n"
      "  - {a: [-" +
      h + ", -" + h + "], b: [" + h + ", -" + h +
      "]}\n"
      "  - {a: [" +
      h + ", -" + h + "], b: [" + h + ", " + h +
      "]}\n"
      "  - {a: [" +
      h + ", " + h + "], b: [-" + h + ", " + h +
      "]}\n"
      "  - {a: [-" +
      h + ", " + h + "], b: [-" + h + ", -" + h +
      "]}\n"
      "rooms:\n"
      "  - {name: r, polygon: [[-" +
      h + ", -" + h + "], [" + h + ", -" + h + "], [" + h + ", " + h + "], [-" + h + ", " + h +
      "]], base_station: [0, 0, 0]}\n"
      "base: {start: [0, 0, 0]}\n"
      "explorer: {start: [1, 1, 0]}\n";
  return worldFromYaml(yaml, "square_room.yaml");
}

double squareDistance(double half, const Eigen::Vector2d& p, double angle) {
  // Distance from p inside the square to its boundary along direction angle.
  const double c = std::cos(angle), s = std::sin(angle);
  double t = 1e300;
  if (c > 1e-12) t = std::min(t, (half - p.x()) / c);
  if (c < -1e-12) t = std::min(t, (-half - p.x()) / c);
  if (s > 1e-12) t = std::min(t, (half - p.y()) / s);
  if (s < -1e-12) t = std::min(t, (-half - p.y()) / s);
  return t;
}

}  // namespace

TEST_CASE("noiseless laser ranges match analytic distances in a square room", "[sim][laser]") {
  const World w = squareRoom(3.0);
  LaserParams lp;
  lp.sigma = 0.0;
  for (const Pose2 sensor : {Pose2(0, 0, 0), Pose2(0.7, -1.3, 0.4), Pose2(-2.5, 2.2, -2.9)}) {
    const auto r = simulateLaserScan(w, sensor, {}, lp, nullptr);
    REQUIRE(r.size() == 4096u);
    double worst = 0;
    for (int i = 0; i < lp.beams; ++i) {
      const double a = sensor.theta + laserAngleMin() + i * laserIncrement(lp);
      const double expected = squareDistance(3.0, sensor.translation(), a);
      REQUIRE(r[i] > 0.0f);
      worst = std::max(worst, std::abs(r[i] - expected));
    }
    CHECK(worst < 1e-5);  // float storage
  }
}

TEST_CASE("laser encodes no return as zero beyond range_max", "[sim][laser]") {
  const World w = squareRoom(8.0);
  LaserParams lp;
  lp.range_max = 9.0;
  const auto r = simulateLaserScan(w, Pose2(0, 0, 0), {}, lp, nullptr);
  int zeros = 0;
  for (int i = 0; i < lp.beams; ++i) {
    const double a = laserAngleMin() + i * laserIncrement(lp);
    const double expected = squareDistance(8.0, {0, 0}, a);
    if (expected > 9.0) {
      CHECK(r[i] == 0.0f);
      ++zeros;
    } else {
      CHECK(std::abs(r[i] - expected) < 1e-4);
    }
  }
  CHECK(zeros > 1000);  // the corners are farther than 9 m
}

TEST_CASE("laser noise has the configured sigma and a fixed seed repeats", "[sim][laser]") {
  const World w = squareRoom(3.0);
  LaserParams lp;  // sigma 3 mm
  std::mt19937_64 rng1(7), rng2(7);
  const auto a = simulateLaserScan(w, Pose2(0.2, 0.1, 0.3), {}, lp, &rng1);
  const auto b = simulateLaserScan(w, Pose2(0.2, 0.1, 0.3), {}, lp, &rng2);
  CHECK(a == b);
  lp.sigma = 0.0;
  const auto c = simulateLaserScan(w, Pose2(0.2, 0.1, 0.3), {}, lp, nullptr);
  double ss = 0;
  for (int i = 0; i < lp.beams; ++i) ss += (a[i] - c[i]) * (a[i] - c[i]);
  const double sd = std::sqrt(ss / lp.beams);
  CHECK(sd == Approx(0.003).epsilon(0.06));
}

TEST_CASE("laser sees two fins of the three-plane target at 12 m with 8 to 14 points each",
          "[sim][laser]") {
  const World w = squareRoom(20.0);
  const tether::common::ThreePlaneTarget tgt;
  LaserParams lp;
  lp.sigma = 0.0;
  const Pose2 sensor(-6.0, -2.0, 0.3);
  for (double beta_deg : {0.0, 37.0, -121.0}) {
    const double beta = deg2rad(beta_deg);  // world direction from the sensor to the target
    const Eigen::Vector2d c =
        sensor.translation() + 12.0 * Eigen::Vector2d(std::cos(beta), std::sin(beta));
    // Turn the target so that the 140° gap (between fins 2 and 0) faces the sensor.
    const Pose2 target(c.x(), c.y(), beta + kPi - deg2rad(290.0));
    const auto r = simulateLaserScan(w, sensor, {target}, lp, nullptr);
    int on_fin[3] = {0, 0, 0};
    int near_target_off_fin = 0;
    for (int i = 0; i < lp.beams; ++i) {
      if (r[i] == 0.0f) continue;
      const double a = sensor.theta + laserAngleMin() + i * laserIncrement(lp);
      const Eigen::Vector2d p =
          sensor.translation() + r[i] * Eigen::Vector2d(std::cos(a), std::sin(a));
      if ((p - c).norm() > 0.5) continue;
      bool hit = false;
      for (int f = 0; f < 3; ++f) {
        if (pointSegmentDistance(p, c, tgt.finTip(target, f)) < 1e-4) {
          ++on_fin[f];
          hit = true;
          break;
        }
      }
      if (!hit) ++near_target_off_fin;
    }
    CHECK(near_target_off_fin == 0);  // no body, nothing but fins
    CHECK(on_fin[0] >= 8);
    CHECK(on_fin[0] <= 14);
    CHECK(on_fin[2] >= 8);
    CHECK(on_fin[2] <= 14);
    CHECK(on_fin[1] == 0);  // behind the centre
  }
}

TEST_CASE("castBeams rasterises segments across the angle wrap", "[sim][laser]") {
  // A short segment straddling the -pi/pi seam behind the sensor.
  const std::vector<Segment> segs{{{-2.0, -0.5}, {-2.0, 0.5}}};
  const auto d = castBeams(segs, Pose2(0, 0, 0), -kPi, 2 * kPi / 360, 360, 10.0);
  CHECK(d[0] == Approx(2.0));  // beam 0 points at -pi
  CHECK(d[5] == Approx(2.0 / std::cos(deg2rad(5.0))));
  CHECK(d[355] == Approx(2.0 / std::cos(deg2rad(5.0))));
  CHECK(std::isinf(d[180]));
}
