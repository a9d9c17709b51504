#include <catch2/catch.hpp>
#include <vector>

#include "property/reading_pairing.h"

using namespace tether::property;

namespace {

// 10 Hz poses: still at (1, 1) for 3 s, driving +x at 0.2 m/s for 2 s, still at (1.4, 1) for
// 3 s. Odometry reads 5 cm off in y throughout.
std::vector<PoseRecord> trajectory() {
  std::vector<PoseRecord> out;
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.1 * k;
    PoseRecord p;
    p.utime = 1000000 + 100000 * k;
    const double x = t < 3 ? 1.0 : (t < 5 ? 1.0 + 0.2 * (t - 3) : 1.4);
    p.fused = {x, 1.0};
    p.odometry = {x, 1.05};
    p.fused_cov = (t < 4 ? 1e-6 : 4e-6) * Eigen::Matrix2d::Identity();
    out.push_back(p);
  }
  return out;
}

}  // namespace

TEST_CASE("readings pair with the pose at their time, and a stop becomes one sample",
          "[property][pairing]") {
  std::vector<PropertyReading> readings;
  for (int k = 0; k < 16; ++k) readings.push_back({1000000 + 500000 * k, 10.0 + k % 2, 0.2});
  readings.push_back({500000, 1.0, 0.2});  // before the first pose
  const Pairing p = pairReadings(trajectory(), readings, PoseSource::kFused);
  // Readings at 0.5 s steps from 0 s (no pose 0.5 s before it, nor for the one at -0.5 s):
  // 0.5..2.5 s still; 3.0 s moving (1 m at 2.5 s, 1.1 m at 3.5 s: 0.1 m/s) and so on to 5.0 s;
  // 5.5..7.5 s still.
  CHECK(p.unpaired == 2);
  CHECK(p.moving == 5);
  CHECK(p.still == 5 + 5);
  REQUIRE(p.samples.size() == 2u);
  CHECK(p.samples[0].position.x() == Approx(1.0));
  CHECK(p.samples[1].position.x() == Approx(1.4));
  CHECK(p.samples[0].value == Approx((11 + 10 + 11 + 10 + 11) / 5.0));
  CHECK(p.samples[0].sigma == Approx(0.2 / std::sqrt(5.0)));
  CHECK(p.samples[0].position_cov(0, 0) == Approx(1e-6));
  CHECK(p.samples[1].position_cov(1, 1) == Approx(4e-6));
  const Pairing o = pairReadings(trajectory(), readings, PoseSource::kOdometry);
  REQUIRE(o.samples.size() == 2u);
  CHECK(o.samples[1].position.y() == Approx(1.05));
  CHECK(o.samples[1].position_cov.norm() == 0.0);
}
