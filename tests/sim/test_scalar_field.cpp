#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "common/param_reader.h"
#include "sim/property_sensor.h"
#include "sim/world.h"

using tether::common::ParamError;
using namespace tether::sim;

namespace {

// A valid world without textures; the field entries are appended.
const char* kRoom = R"(
walls:
  - {a: [0, 0], b: [3, 0]}
  - {a: [3, 0], b: [3, 3]}
  - {a: [3, 3], b: [0, 3]}
  - {a: [0, 3], b: [0, 0]}
rooms:
  - {name: r, polygon: [[0, 0], [3, 0], [3, 3], [0, 3]], base_station: [1, 1, 0]}
base: {start: [1, 1, 0]}
explorer: {start: [2, 1, 90]}
)";

const char* kField = R"(fields:
  - name: radiation_uSv_h
    units: uSv/h
    background: 0.2
    gradient: [0.1, -0.05]
    sources:
      - {position: [1, 2], amplitude: 1.5, sigma: 0.4}
      - {position: [2.5, 0.5], amplitude: -0.3, sigma: 0.2}
    sensor: {noise_sigma: 0.05, rate_hz: 4}
)";

std::string withField(const std::string& field) { return std::string(kRoom) + field; }

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  REQUIRE(p != std::string::npos);
  return s.replace(p, from.size(), to);
}

void requireError(const std::string& yaml, const std::vector<std::string>& parts) {
  try {
    worldFromYaml(yaml, "bad_field.yaml");
    FAIL("no error for a bad field");
  } catch (const ParamError& e) {
    const std::string msg = e.what();
    INFO(msg);
    CHECK(msg.find("bad_field.yaml") != std::string::npos);
    for (const auto& p : parts) CHECK(msg.find(p) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("a world's field: its value and gradient at a point", "[sim][field]") {
  const World w = worldFromYaml(withField(kField), "field.yaml");
  REQUIRE(w.fields.size() == 1u);
  const ScalarField* f = w.field("radiation_uSv_h");
  REQUIRE(f != nullptr);
  CHECK(w.field("temperature_c") == nullptr);
  CHECK(f->units == "uSv/h");
  CHECK(f->noise_sigma == 0.05);
  CHECK(f->rate_hz == 4.0);
  // At the first source's centre: background, gradient, the full amplitude, the second source
  // 1.58 sigma... far enough to be computed by hand.
  const Eigen::Vector2d p(1, 2);
  const double second = -0.3 * std::exp(-(1.5 * 1.5 + 1.5 * 1.5) / (2 * 0.04));
  CHECK(fieldValue(*f, p) == Approx(0.2 + 0.1 * 1 - 0.05 * 2 + 1.5 + second).margin(1e-12));
  // Far from both sources only the plane remains.
  CHECK(fieldValue(*f, {30, -20}) == Approx(0.2 + 3 + 1).margin(1e-9));
  // The gradient against central differences.
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(1.3, 1.8), Eigen::Vector2d(2.4, 0.6)}) {
    const double h = 1e-6;
    const Eigen::Vector2d num(
        (fieldValue(*f, q + Eigen::Vector2d(h, 0)) - fieldValue(*f, q - Eigen::Vector2d(h, 0))) /
            (2 * h),
        (fieldValue(*f, q + Eigen::Vector2d(0, h)) - fieldValue(*f, q - Eigen::Vector2d(0, h))) /
            (2 * h));
    CHECK((fieldGradient(*f, q) - num).norm() < 1e-6);
  }
}

TEST_CASE("the shipped field world declares its field", "[sim][field]") {
  const World w = loadWorld("tiny_field");
  REQUIRE(w.field("radiation_uSv_h") != nullptr);
  CHECK(loadWorld("tiny").fields.empty());
}

TEST_CASE("bad fields are errors naming file, key and value", "[sim][field]") {
  requireError(withField(replace(kField, "name: radiation_uSv_h", "units_only: 1")),
               {"fields[0]", "name", "required"});
  requireError(withField(replace(kField, "radiation_uSv_h", "radiation uSv/h")),
               {"fields[0].name", "radiation uSv/h"});
  requireError(withField(replace(kField, "sigma: 0.4", "sigma: 0")), {"sources[0].sigma"});
  requireError(withField(replace(kField, "position: [1, 2]", "position: [1]")),
               {"sources[0].position", "1 numbers"});
  requireError(withField(replace(kField, "amplitude: 1.5, ", "")),
               {"sources[0].amplitude", "required"});
  requireError(withField(replace(kField, "gradient: [0.1, -0.05]", "gradient: [a, b]")),
               {"fields[0].gradient", "'a'"});
  requireError(withField(replace(kField, "rate_hz: 4", "rate_hz: 0")), {"sensor.rate_hz"});
  requireError(withField(replace(kField, "noise_sigma: 0.05", "noise_sigma: -1")),
               {"sensor.noise_sigma"});
  requireError(withField(replace(kField, "background: 0.2", "backgorund: 0.2")), {"backgorund"});
  const std::string twice = std::string(kField) + std::string(kField).substr(8);
  requireError(withField(twice), {"fields[1].name", "second field"});
}

TEST_CASE("the property sensor: the true value plus noise of the stated sigma, at its rate",
          "[sim][field]") {
  ScalarField f;
  f.name = "t";
  f.background = 3.0;
  f.sources.push_back({{0.0, 0.0}, 2.0, 0.5});
  f.noise_sigma = 0.1;
  f.rate_hz = 5.0;
  PropertySensor sensor(f, 42, 1000000);
  const Eigen::Vector2d at(0.2, -0.1);
  const double truth = fieldValue(f, at);
  const int n = 4000;
  double sum = 0, sum2 = 0;
  int taken = 0;
  // 50 Hz steps for n / 5 seconds: one reading every 10 steps.
  for (int64_t u = 1000000; taken < n; u += 20000) {
    if (!sensor.due(u)) continue;
    const PropertyReading r = sensor.read(at, u);
    CHECK(r.sigma == 0.1);
    sum += r.value - truth;
    sum2 += (r.value - truth) * (r.value - truth);
    ++taken;
    if (taken == n) CHECK(u == 1000000 + (n - 1) * 200000);
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  // Standard errors: 0.1 / sqrt(4000) = 0.0016 for the mean, about 1.1 % for the sd.
  CHECK(std::abs(mean) < 4 * 0.0016);
  CHECK(sd == Approx(0.1).epsilon(0.045));
  f.noise_sigma = 0.0;
  PropertySensor exact(f, 1, 0);
  CHECK(exact.read(at, 0).value == truth);
}
