// Statistics of single scans (datasets/scan_statistics.h) on scans made by hand with known
// noise, edges and dropouts (a real log: test_scan_statistics_realdata.cpp).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/angle.h"
#include "datasets/scan_statistics.h"

using namespace tether;
using common::deg2rad;

namespace {

// 361 beams over 180° (-90° .. 90°) against the wall x = d, ranges from `range` (m at angle).
template <typename F>
tracker::LaserScan scanOf(F range) {
  std::vector<float> r(361);
  const double a0 = -common::kPi / 2, inc = common::kPi / 360;
  for (int i = 0; i < 361; ++i) r[i] = static_cast<float>(range(i, a0 + i * inc));
  return tracker::LaserScan::uniform(std::move(r), a0, inc, 0.0, 49.9);
}

}  // namespace

TEST_CASE("wall residuals measure the range noise, binned by range and incidence",
          "[datasets][scan_statistics]") {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.01);
  datasets::ScanStatistics all;
  for (int k = 0; k < 30; ++k) {
    // A wall 3 m ahead; beams beyond ±60° miss it (no return).
    all.add(datasets::scanStatistics(scanOf([&](int, double a) {
      return std::abs(a) < deg2rad(60) ? 3.0 / std::cos(a) + n(rng) : 0.0;
    })));
  }
  CHECK(all.walls >= 30);
  // Noise along the beam: perpendicular to the wall it is cos(incidence) of it.
  CHECK(all.residual_by_incidence[0].rms() == Approx(0.01 * std::cos(deg2rad(15))).epsilon(0.12));
  CHECK(all.residual_by_incidence[1].rms() == Approx(0.01 * std::cos(deg2rad(45))).epsilon(0.12));
  CHECK(all.residual_by_range[1].points > 0);  // 3-4 m ...
  CHECK(all.residual_by_range[2].points > 0);  // ... and 4-6 m
  CHECK(all.residual_by_range[0].points == 0);
  CHECK(all.dropoutRate() == 0.0);
}

TEST_CASE("an edge with a point between its surfaces counts as a mixed pixel",
          "[datasets][scan_statistics]") {
  // A near wall (x = 2) on the right half, a far one (x = 4.5) on the left; beam 180 (0°) lies
  // between at 3.2 m: 48 % of the way from the near surface to the far one.
  const auto s = datasets::scanStatistics(scanOf([](int i, double a) {
    if (std::abs(a) > deg2rad(40)) return 0.0;
    if (i == 180) return 3.2;
    return (i < 180 ? 2.0 : 4.5) / std::cos(a);
  }));
  CHECK(s.edges == 1);
  CHECK(s.edges_with_mixed == 1);
  REQUIRE(s.mixed_fractions.size() == 1);
  CHECK(s.mixed_fractions[0] == Approx(0.48).margin(0.01));
  CHECK(s.mixed_offsets[0] == Approx(1.2).margin(0.01));
  CHECK(s.edges_by_step[1].edges == 1);  // a 2.5 m step: bin 1-3 m
  // The same edge without the mixed pixel: an edge, none mixed.
  const auto clean = datasets::scanStatistics(scanOf([](int i, double a) {
    if (std::abs(a) > deg2rad(40)) return 0.0;
    return (i <= 180 ? 2.0 : 4.5) / std::cos(a);
  }));
  CHECK(clean.edges == 1);
  CHECK(clean.edges_with_mixed == 0);
}

TEST_CASE("beams missing on a surface are dropouts, lone points off it are isolated",
          "[datasets][scan_statistics]") {
  const auto s = datasets::scanStatistics(scanOf([](int i, double a) {
    if (std::abs(a) > deg2rad(60)) return 0.0;
    if (i % 40 == 0) return 0.0;   // dropouts
    if (i % 40 == 10) return 1.0;  // something in front
    return 3.0 / std::cos(a);
  }));
  // 241 beams see the wall, 6 of them are dropped and 6 lone points.
  CHECK(s.surface_dropouts == 6);
  CHECK(s.isolated_points == 6);
  CHECK(s.dropoutRate() == Approx(6.0 / s.surface_beams));
  CHECK(s.surface_beams > 200);
}
