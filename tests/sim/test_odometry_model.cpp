#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/angle.h"
#include "sim/diff_drive.h"
#include "sim/odometry_model.h"

using tether::common::kPi;
using tether::common::Pose2;
using namespace tether::sim;

namespace {

// Drives the true robot exactly (no motion noise) along `legs` of (v, omega, seconds) and
// returns the odometry's final position and heading errors.
struct Errors {
  double pos, heading;
};

Errors drive(const std::vector<std::array<double, 3>>& legs, const OdometryErrorParams& e,
             std::mt19937_64* rng) {
  const double B = 0.4, dt = 0.01;
  Pose2 truth(0, 0, 0);
  OdometryModel odo(e, B, truth);
  for (const auto& leg : legs) {
    const int steps = static_cast<int>(std::lround(leg[2] / dt));
    for (int i = 0; i < steps; ++i) {
      WheelTravel w{leg[0] * dt - 0.5 * B * leg[1] * dt, leg[0] * dt + 0.5 * B * leg[1] * dt};
      odo.step(w, rng);
      truth = integrateArc(truth, leg[0], leg[1], dt);
    }
  }
  const Pose2& o = odo.reading().pose;
  return {(o.translation() - truth.translation()).norm(),
          std::abs(tether::common::angleDiff(o.theta, truth.theta))};
}

// Back-and-forth lanes of `lane` metres, with `spins` full in-place turns at each lane end.
std::vector<std::array<double, 3>> lanes(int n, double lane, int spins) {
  std::vector<std::array<double, 3>> legs;
  for (int i = 0; i < n; ++i) {
    legs.push_back({0.4, 0.0, lane / 0.4});
    for (int s = 0; s < spins; ++s) legs.push_back({0.0, 1.0, 2 * kPi});
    const double turn = (i % 2 ? -1.0 : 1.0);
    legs.push_back({0.0, turn, kPi / 2});
    legs.push_back({0.4, 0.0, 0.5 / 0.4});
    legs.push_back({0.0, turn, kPi / 2});
  }
  return legs;
}

double rmsError(const std::vector<std::array<double, 3>>& legs, int trials, double* heading_rms) {
  const OdometryErrorParams e;
  double ss = 0, hs = 0;
  for (int t = 0; t < trials; ++t) {
    std::mt19937_64 rng(100 + t);
    const Errors err = drive(legs, e, &rng);
    ss += err.pos * err.pos;
    hs += err.heading * err.heading;
  }
  if (heading_rms) *heading_rms = std::sqrt(hs / trials);
  return std::sqrt(ss / trials);
}

}  // namespace

TEST_CASE("systematic odometry errors match their analytic effect", "[sim][odometry]") {
  OdometryErrorParams e;
  e.sigma_wheel = e.sigma_turn = e.slip_rate = 0.0;
  // Straight 10 m: the heading error is (right_scale - left_scale) * 10 / assumed wheelbase.
  const Errors straight = drive({{0.5, 0.0, 20.0}}, e, nullptr);
  const double expected = (e.left_scale - e.right_scale) * 10.0 / (0.4 * e.wheelbase_scale);
  CHECK(straight.heading == Approx(expected).epsilon(1e-6));
  // One full turn in place: the heading error is 2pi * (mean scale / wheelbase_scale - 1).
  const Errors spin = drive({{0.0, 1.0, 2 * kPi}}, e, nullptr);
  const double k = 0.5 * (e.left_scale + e.right_scale) / e.wheelbase_scale;
  CHECK(spin.heading == Approx(2 * kPi * std::abs(k - 1.0)).epsilon(1e-3));
  // Perfect odometry when every error is switched off.
  OdometryErrorParams none = e;
  none.left_scale = none.right_scale = none.wheelbase_scale = 1.0;
  const Errors perfect = drive(lanes(3, 4.0, 1), none, nullptr);
  CHECK(perfect.pos < 1e-9);
  CHECK(perfect.heading < 1e-9);
}

TEST_CASE("odometry error grows with distance to tens of centimetres after 20 m",
          "[sim][odometry]") {
  double h5 = 0, h20 = 0;
  const double e5 = rmsError(lanes(1, 4.0, 0), 40, &h5);    // ~5 m of path
  const double e20 = rmsError(lanes(4, 4.0, 0), 40, &h20);  // ~20 m of path
  INFO("rms position error 5 m: " << e5 << " m, 20 m: " << e20 << " m");
  CHECK(e20 > 2.0 * e5);
  CHECK(e20 > 0.08);
  CHECK(e20 < 0.8);
  CHECK(h20 > h5);
}

TEST_CASE("odometry error grows faster with many in-place rotations", "[sim][odometry]") {
  double h0 = 0, h2 = 0;
  const double e0 = rmsError(lanes(4, 4.0, 0), 40, &h0);
  const double e2 = rmsError(lanes(4, 4.0, 2), 40, &h2);  // two full spins at each lane end
  INFO("20 m without spins: " << e0 << " m, " << h0 << " rad; with spins: " << e2 << " m, " << h2
                              << " rad");
  CHECK(e2 > 1.5 * e0);
  CHECK(h2 > 1.5 * h0);
}

TEST_CASE("the drive obeys acceleration and speed limits and rejects absurd commands",
          "[sim][drive]") {
  DiffDriveParams p;
  DiffDrive d(p, Pose2(0, 0, 0));
  CHECK_FALSE(d.setCommand({std::nan(""), 0.0}));
  CHECK_FALSE(d.setCommand({0.1, std::numeric_limits<double>::infinity()}));
  CHECK_FALSE(d.setCommand({p.reject_v * 1.01, 0.0}));
  CHECK(d.setCommand({2.0, 0.0}));  // above max_v, below absurd: clamped
  CHECK(d.command().v == Approx(p.max_v));
  double v = 0, w = 0;
  const double dt = 0.01;
  for (int i = 0; i < 10; ++i) {
    const Pose2 next = d.propose(dt, nullptr, nullptr, &v, &w);
    d.commit(next, v, w);
  }
  CHECK(d.v() == Approx(10 * dt * p.max_accel));
  for (int i = 0; i < 200; ++i) {
    const Pose2 next = d.propose(dt, nullptr, nullptr, &v, &w);
    d.commit(next, v, w);
  }
  CHECK(d.v() == Approx(p.max_v));
  // An arc integrates exactly: a full circle returns to the start.
  const Pose2 c = integrateArc(Pose2(1, 2, 0.3), 0.5, 0.25, 2 * kPi / 0.25);
  CHECK(c.x == Approx(1.0).margin(1e-9));
  CHECK(c.y == Approx(2.0).margin(1e-9));
}
