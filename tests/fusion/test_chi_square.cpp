#include <catch2/catch.hpp>

#include "fusion/chi_square.h"
#include "fusion/consistency.h"
#include "fusion/gated_update.h"

using namespace tether::fusion;

TEST_CASE("chi-square quantiles match tabulated values", "[fusion][chi2]") {
  // Standard table values.
  CHECK(chiSquareQuantile(0.95, 1) == Approx(3.8415).epsilon(1e-4));
  CHECK(chiSquareQuantile(0.95, 2) == Approx(5.9915).epsilon(1e-4));
  CHECK(chiSquareQuantile(0.95, 3) == Approx(7.8147).epsilon(1e-4));
  CHECK(chiSquareQuantile(0.999, 2) == Approx(13.8155).epsilon(1e-4));
  CHECK(chiSquareQuantile(0.025, 3) == Approx(0.2158).epsilon(1e-3));
  CHECK(chiSquareQuantile(0.975, 100) == Approx(129.561).epsilon(1e-4));
  CHECK(chiSquareQuantile(0.025, 100) == Approx(74.222).epsilon(1e-4));
  // Exact for 2 dof: -2 ln(1 - p).
  CHECK(chiSquareCdf(-2.0 * std::log(1.0 - 0.7), 2) == Approx(0.7).epsilon(1e-10));
  CHECK_THROWS(chiSquareQuantile(1.0, 3));
}

TEST_CASE("average NEES bounds narrow with more runs", "[fusion][chi2]") {
  const auto b10 = averageNeesBounds(3, 10);
  const auto b100 = averageNeesBounds(3, 100);
  CHECK(b10.first < 3.0);
  CHECK(b10.second > 3.0);
  CHECK(b100.first > b10.first);
  CHECK(b100.second < b10.second);
  // 100 runs x 3 dof: chi2(300) quantiles / 100.
  CHECK(b100.first == Approx(2.539).epsilon(2e-3));
  CHECK(b100.second == Approx(3.4992).epsilon(2e-3));
}

TEST_CASE("gate thresholds and a disabled gate", "[fusion][gate]") {
  Gate g(0.99);
  CHECK(g.threshold(2) == Approx(9.2103).epsilon(1e-4));
  Gate off(0.0);
  CHECK_FALSE(off.enabled());
  CHECK(std::isinf(off.threshold(3)));
  CHECK_THROWS(Gate(1.0));
}
