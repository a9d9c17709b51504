// BASE_LASER's millimetre ranges: every count a laser_scan_t can carry survives encoding, and a
// range in metres comes back within half a millimetre; older logs' float scans read as before.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/laser_scan_lcm.h"
#include "common/lcm_decode.h"
#include "common/message_validation.h"

using namespace tether::common;

namespace {
template <typename Msg>
Msg roundTrip(const Msg& m) {
  std::vector<uint8_t> buf(m.getEncodedSize());
  REQUIRE(m.encode(buf.data(), 0, static_cast<int>(buf.size())) == static_cast<int>(buf.size()));
  Msg out;
  REQUIRE(decodeMessage(buf.data(), buf.size(), out));
  return out;
}
}  // namespace

TEST_CASE("every millimetre count from 0 to 65535 survives a laser_scan_t round trip",
          "[laser_scan]") {
  LaserScanMetres s;
  s.utime = 123456789;
  s.angle_min = -3.14159f;
  s.angle_increment = 0.0015339808f;
  s.range_min = 0.05f;
  s.range_max = 65.535f;
  for (int mm = 0; mm <= 65535; ++mm) s.ranges.push_back(0.001f * static_cast<float>(mm));
  const tether::laser_scan_t m = laserScanMessage(s);
  REQUIRE(m.num_ranges == 65536);
  CHECK_FALSE(validate(m));
  const tether::laser_scan_t back = roundTrip(m);
  CHECK(back.utime == s.utime);
  CHECK(back.angle_min == s.angle_min);
  CHECK(back.angle_increment == s.angle_increment);
  CHECK(back.range_max == s.range_max);
  const LaserScanMetres metres = scanInMetres(back);
  int wrong = 0;
  for (int mm = 0; mm <= 65535; ++mm) {
    if (static_cast<uint16_t>(back.ranges_mm[mm]) != mm) ++wrong;
    if (std::abs(metres.ranges[mm] - 0.001 * mm) > 1e-5) ++wrong;
  }
  CHECK(wrong == 0);
  CHECK(metres.ranges.back() == Approx(65.535).epsilon(1e-7));
}

TEST_CASE("ranges in metres round to the nearest millimetre and no return stays 0",
          "[laser_scan]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> range(0.0005f, 65.5f);
  double worst = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const float r = range(rng);
    worst = std::max(worst, std::abs(rangeFromMillimetres(rangeToMillimetres(r)) - double{r}));
  }
  CHECK(worst <= 0.0005 + 1e-5);  // and the float's own steps, 4 um at 65 m
  CHECK(worst > 0.0004);          // the rounding is to millimetres, not finer
  CHECK(rangeToMillimetres(0.0f) == 0);
  CHECK(rangeToMillimetres(-1.0f) == 0);
  CHECK(rangeToMillimetres(std::numeric_limits<float>::quiet_NaN()) == 0);
  CHECK(rangeToMillimetres(0.0001f) == 1);  // a return, however close, is no "no return"
  CHECK(static_cast<uint16_t>(rangeToMillimetres(100.0f)) == 65535);
  CHECK(rangeToMillimetres(1.2344f) == 1234);
  CHECK(rangeToMillimetres(1.2346f) == 1235);
}

TEST_CASE("an older log's float scan reads unrounded and upgrades to millimetres", "[laser_scan]") {
  tether::laser_scan_f32_t old{};
  old.utime = 5;
  old.angle_min = -1.0f;
  old.angle_increment = 0.01f;
  old.range_min = 0.05f;
  old.range_max = 12.0f;
  old.ranges = {0.0f, 1.23456f, 11.9999f};
  old.num_ranges = 3;
  CHECK_FALSE(validate(old));
  CHECK(scanInMetres(roundTrip(old)).ranges == old.ranges);
  const tether::laser_scan_t now = upgradeLaserScan(old);
  CHECK(now.ranges_mm == std::vector<int16_t>{0, 1235, 12000});
  CHECK(now.range_max == old.range_max);
  CHECK(now.utime == 5);
  // The two types differ in fingerprint: neither decodes as the other.
  std::vector<uint8_t> buf(old.getEncodedSize());
  old.encode(buf.data(), 0, static_cast<int>(buf.size()));
  tether::laser_scan_t wrong;
  CHECK_FALSE(decodeMessage(buf.data(), buf.size(), wrong));
}

TEST_CASE("a laser_scan_t with a limit beyond its millimetres is invalid", "[laser_scan]") {
  tether::laser_scan_t m{};
  m.angle_increment = 0.01f;
  m.range_max = 80.0f;
  m.ranges_mm = {1000};
  m.num_ranges = 1;
  CHECK(validate(m));
  m.range_max = 65.535f;
  CHECK_FALSE(validate(m));
  m.num_ranges = 2;
  CHECK(validate(m));
}
