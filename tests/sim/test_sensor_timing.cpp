// The simulated drivers' stamps and publication times, and the robots' clocks.
#include <catch2/catch.hpp>
#include <cmath>

#include "common/param_reader.h"
#include "sim/sensor_timing.h"

using namespace tether::sim;

namespace {
constexpr int64_t kStart = 1000000;

struct Moments {
  double n = 0, sum = 0, sq = 0;
  void add(double v) {
    ++n;
    sum += v;
    sq += v * v;
  }
  double mean() const { return sum / n; }
  double std() const { return std::sqrt(std::max(0.0, sq / n - mean() * mean())); }
};
}  // namespace

TEST_CASE("disabled timing stamps with simulation time and publishes at once", "[sim][timing]") {
  SensorTiming t;  // enabled = false: the ideal profile
  DriverTiming d(t, 1, kStart);
  for (Stream s : {Stream::kBaseLaser, Stream::kExplorerOdometry, Stream::kExplorerCamera}) {
    const Delivery a = d.deliver(s, 2000000);
    CHECK(a.stamp == 2000000);
    CHECK(a.publish_utime == 2000000);
  }
  const Delivery scan = d.deliver(Stream::kBaseLaser, 1900000, 2000000);
  CHECK(scan.stamp == 1900000);
  CHECK(scan.publish_utime == 2000000);
  CHECK(d.clock(Stream::kExplorerOdometry, 5000000) == 5000000);
}

TEST_CASE("messages arrive late by the latency and are stamped within the jitter",
          "[sim][timing]") {
  SensorTiming t;
  t.enabled = true;
  t.laser = {0.020, 0.002};
  t.camera = {0.060, 0.010};
  t.sync_error = 0.0;
  DriverTiming d(t, 7, kStart);
  Moments delay, stamp_error, cam_delay;
  int64_t last_publish = 0;
  for (int k = 0; k < 4000; ++k) {
    const int64_t t0 = kStart + 100000 * k, t_end = t0 + 100000;  // a 0.1 s scan
    const Delivery s = d.deliver(Stream::kBaseLaser, t0, t_end);
    delay.add(1e-6 * (s.publish_utime - t_end));
    stamp_error.add(1e-6 * (s.stamp - t0));
    CHECK(s.publish_utime >= last_publish);  // first in, first out
    last_publish = s.publish_utime;
    cam_delay.add(1e-6 * (d.deliver(Stream::kExplorerCamera, t0).publish_utime - t0));
  }
  CHECK(delay.mean() == Approx(0.020).margin(0.0002));
  CHECK(delay.std() == Approx(0.002).epsilon(0.1));
  CHECK(std::abs(stamp_error.mean()) < 0.0002);
  CHECK(stamp_error.std() == Approx(0.002).epsilon(0.1));
  CHECK(cam_delay.mean() == Approx(0.060).margin(0.001));
}

TEST_CASE("synchronised clocks agree to the sync error, free ones drift apart", "[sim][timing]") {
  SensorTiming t;
  t.enabled = true;
  t.sync_error = 50e-6;
  Moments offsets;
  for (uint64_t seed = 1; seed <= 300; ++seed) {
    DriverTiming d(t, seed, kStart);
    offsets.add(d.explorerClockOffset(kStart + 600000000));     // ten minutes later: no drift
    CHECK(d.clock(Stream::kBaseOdometry, 3000000) == 3000000);  // the base is the reference
  }
  CHECK(offsets.std() == Approx(50e-6).epsilon(0.15));
  t.synchronised = false;
  t.free_offset = 0.35;
  t.free_drift_ppm = 20.0;
  DriverTiming f(t, 1, kStart);
  CHECK(f.explorerClockOffset(kStart) == Approx(0.35));
  CHECK(f.explorerClockOffset(kStart + 1000000000) == Approx(0.35 + 20e-6 * 1000));
  CHECK(f.clock(Stream::kExplorerOdometry, kStart) - kStart == 350000);
  CHECK(f.clock(Stream::kBaseLaser, kStart) == kStart);
}

TEST_CASE("the world's timing block is read with units and errors named", "[sim][timing]") {
  auto r = tether::common::ParamReader::fromString(
      "laser: {latency_ms: 12, jitter_ms: 1.5}\ncamera: {latency_ms: 80}\n"
      "synchronised: false\nsync_error_us: 20\nfree_offset_s: -2\nfree_drift_ppm: 50\n",
      "w.yaml");
  SensorTiming t;
  readSensorTiming(r, t);
  r.finish();
  CHECK(t.laser.latency == Approx(0.012));
  CHECK(t.laser.jitter == Approx(0.0015));
  CHECK(t.camera.latency == Approx(0.080));
  CHECK(t.odometry.latency == Approx(0.010));  // default kept
  CHECK_FALSE(t.synchronised);
  CHECK(t.sync_error == Approx(20e-6));
  CHECK(t.free_offset == Approx(-2.0));
  auto bad = tether::common::ParamReader::fromString("laser: {latency: 12}\n", "w.yaml");
  readSensorTiming(bad, t);
  CHECK_THROWS_WITH(bad.finish(), Catch::Contains("laser.latency"));
}
