// The realistic laser's error sources, each alone, against its configured magnitude.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/angle.h"
#include "sim/laser_model.h"
#include "sim/realistic_laser.h"
#include "sim/sensor_profile.h"

using tether::common::deg2rad;
using tether::common::kPi;
using tether::common::Pose2;
using namespace tether::sim;

namespace {

using Segments = std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>;

// Every error source off: what each test switches on is then alone.
LaserParams quietLaser(int beams = 4096) {
  LaserParams p;
  p.beams = beams;
  p.range_max = 30.0;
  p.errors = LaserErrorParams{};
  p.errors.enabled = true;
  p.errors.echo_separation = 1000.0;
  return p;
}

// A wall along y at x = d, 40 m long.
Segments wallAt(double d) { return {{Eigen::Vector2d(d, -20), Eigen::Vector2d(d, 20)}}; }

std::vector<float> scanOf(const Segments& segs, const LaserParams& p, std::mt19937_64& rng,
                          const Pose2& sensor = Pose2()) {
  return simulateRealisticScan(segs, ScanMotion::still(sensor, {}), laserAngleMin(p),
                               laserIncrement(p), p, rng);
}

double beamAngle(const LaserParams& p, int i) { return laserAngleMin(p) + i * laserIncrement(p); }

struct Stats {
  double n = 0, sum = 0, sq = 0;
  void add(double v) {
    ++n;
    sum += v;
    sq += v * v;
  }
  double mean() const { return sum / n; }
  double std() const { return std::sqrt(std::max(0.0, sq / n - mean() * mean())); }
};

// Range errors on the wall x = d of beams within `half` rad of `angle`.
Stats wallErrors(const LaserParams& p, double d, double angle, double half, int scans,
                 uint64_t seed = 3) {
  std::mt19937_64 rng(seed);
  Stats st;
  for (int k = 0; k < scans; ++k) {
    const auto r = scanOf(wallAt(d), p, rng);
    for (int i = 0; i < p.beams; ++i) {
      const double a = beamAngle(p, i);
      if (std::abs(a - angle) > half || r[i] <= 0) continue;
      st.add(r[i] - d / std::cos(a));
    }
  }
  return st;
}

}  // namespace

TEST_CASE("range noise grows with range and with incidence as configured", "[sim][laser]") {
  LaserParams p = quietLaser();
  p.errors.noise_sigma = 0.004;
  p.errors.noise_per_m = 0.001;
  p.errors.incidence_exponent = 0.5;
  for (double d : {1.0, 5.0, 10.0}) {
    const Stats s = wallErrors(p, d, 0.0, deg2rad(3), 20);
    INFO("range " << d);
    CHECK(std::abs(s.mean()) < 0.001);
    CHECK(s.std() == Approx(std::hypot(0.004, 0.001 * d)).epsilon(0.08));
  }
  // At 60° incidence the range is 2d and the echo half as strong: sigma x 1/sqrt(cos 60°).
  const double d = 3.0;
  const Stats s = wallErrors(p, d, deg2rad(60), deg2rad(0.5), 40);
  const double expected = std::hypot(0.004, 0.001 * 2 * d) / std::sqrt(0.5);
  CHECK(s.std() == Approx(expected).epsilon(0.1));
}

TEST_CASE("range bias is fixed per beam and per scanner", "[sim][laser]") {
  LaserParams p = quietLaser(720);
  p.errors.bias_sigma = 0.01;
  p.errors.beam_bias_sigma = 0.004;
  p.errors.bias_seed = 11;
  std::mt19937_64 rng(1);
  const auto a = scanOf(wallAt(4.0), p, rng), b = scanOf(wallAt(4.0), p, rng);
  CHECK(a == b);  // no noise: the same errors in every scan
  const std::vector<double> bias = laserBeamBiases(p.errors, p.beams);
  Stats per_beam, common_part;
  for (int i = 0; i < p.beams; ++i) per_beam.add(bias[i]);
  CHECK(per_beam.std() == Approx(0.004).epsilon(0.12));
  // Beams that see the wall carry exactly their bias.
  for (int i = 0; i < p.beams; ++i) {
    if (a[i] <= 0) continue;
    CHECK(a[i] - 4.0 / std::cos(beamAngle(p, i)) == Approx(bias[i]).margin(1e-5));
  }
  // The common offset differs between scanners (seeds), drawn with bias_sigma.
  for (uint64_t s = 1; s <= 400; ++s) {
    LaserErrorParams e = p.errors;
    e.bias_seed = s;
    e.beam_bias_sigma = 0.0;
    common_part.add(laserBeamBiases(e, 4)[0]);
  }
  CHECK(common_part.std() == Approx(0.01).epsilon(0.15));
  CHECK(std::abs(common_part.mean()) < 0.002);
}

TEST_CASE("a footprint straddling an edge gives mixed pixels, at the rate its width says",
          "[sim][laser]") {
  // A near wall ending at y = 0 (x = 2) in front of a far wall (x = 6): the edge is seen at
  // bearing 0. With every surface of a footprint merged into one echo (the AccuRange's
  // modulated beam), a beam whose footprint covers both walls returns a range between them.
  LaserParams p = quietLaser(4096);
  p.errors.divergence = 0.01;  // 10 mrad: at 2 m a 20 mm wide footprint
  p.errors.echo_threshold = 0.3;
  const Segments segs{{Eigen::Vector2d(2, -5), Eigen::Vector2d(2, 0)},
                      {Eigen::Vector2d(6, -20), Eigen::Vector2d(6, 20)}};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const double inc = laserIncrement(p);
  Stats mixed;
  for (int k = 0; k < 200; ++k) {
    // Random sub-beam placements of the edge.
    const auto r = scanOf(segs, p, rng, Pose2(0, 0, inc * u(rng)));
    int m = 0;
    for (int i = 0; i < p.beams; ++i) {
      if (std::abs(beamAngle(p, i)) > deg2rad(3) || r[i] <= 0) continue;
      const double near = 2.0 / std::cos(beamAngle(p, i)), far = 6.0 / std::cos(beamAngle(p, i));
      if (r[i] > near + 0.01 && r[i] < far - 0.01) ++m;
    }
    mixed.add(m);
  }
  // Merged echoes: a beam is mixed as soon as its 8 stratified sub-rays fall on both walls,
  // which happens for 7/8 of the placements of the edge within the 10 mrad footprint.
  const double expected = 0.875 * 0.01 / inc;
  CHECK(mixed.mean() == Approx(expected).epsilon(0.25));
  // A pulsed scanner separates echoes 4 m apart: the first strong one, never a mixed pixel.
  p.errors.echo_separation = 0.6;
  int mixed_pulsed = 0;
  for (int k = 0; k < 50; ++k) {
    const auto r = scanOf(segs, p, rng, Pose2(0, 0, inc * u(rng)));
    for (int i = 0; i < p.beams; ++i) {
      if (std::abs(beamAngle(p, i)) > deg2rad(3) || r[i] <= 0) continue;
      const double near = 2.0 / std::cos(beamAngle(p, i)), far = 6.0 / std::cos(beamAngle(p, i));
      if (r[i] > near + 0.01 && r[i] < far - 0.01) ++mixed_pulsed;
    }
  }
  CHECK(mixed_pulsed == 0);
}

TEST_CASE("the three-plane target's fin tips give mixed pixels against the wall behind",
          "[sim][laser]") {
  World w;
  Wall wall;
  wall.a = {5, -3};
  wall.b = {5, 3};
  w.walls.push_back(wall);
  w.laser.errors.enabled = true;  // the AccuRange 4000's sources
  std::mt19937_64 rng(2);
  int between = 0;
  for (int k = 0; k < 20; ++k) {
    const Pose2 target(3.0, 0.0, deg2rad(90 + 7 * k));
    const auto r = simulateLaserScan(w, Pose2(), {target}, w.laser, &rng);
    for (int i = 0; i < w.laser.beams; ++i) {
      const double a = beamAngle(w.laser, i);
      if (std::abs(a) > deg2rad(8) || r[i] <= 0) continue;
      // Neither on a fin (within 0.3 m of the centre) nor on the wall.
      const Eigen::Vector2d q(r[i] * std::cos(a), r[i] * std::sin(a));
      if ((q - target.translation()).norm() > 0.3 && r[i] < 5.0 / std::cos(a) - 0.05) ++between;
    }
  }
  CHECK(between > 0);
  CHECK(between < 20 * 6);  // a few per scan, at the tips only
}

TEST_CASE("scan skew: beams taken while the scanner moves see it where it was", "[sim][laser]") {
  LaserParams p = quietLaser(3600);
  p.rate_hz = 10.0;
  p.errors.scan_skew = true;
  // The scanner drives at 1 m/s towards a wall at x = 5 during the 0.1 s scan; beam 0 points
  // backwards (-pi), the forward beam (index 1800) is taken half way through.
  ScanMotion m;
  m.sensor_start = Pose2(0.0, 0, 0);
  m.sensor_end = Pose2(0.1, 0, 0);
  std::mt19937_64 rng(1);
  const auto r = simulateRealisticScan(wallAt(5.0), m, laserAngleMin(p), laserIncrement(p), p, rng);
  CHECK(r[1800] == Approx(5.0 - 0.05).margin(0.002));
  // A beam at +45° (index 2250, 5/8 of the scan) sees the wall from x = 0.0625.
  CHECK(r[2250] == Approx((5.0 - 0.0625) / std::cos(kPi / 4)).margin(0.003));
  // Without skew everything is where the scan ends.
  p.errors.scan_skew = false;
  const auto s = simulateRealisticScan(wallAt(5.0), m, laserAngleMin(p), laserIncrement(p), p, rng);
  CHECK(s[1800] == Approx(4.9).margin(1e-4));
}

TEST_CASE("a target moving during the scan is seen where it was at its beams' time",
          "[sim][laser]") {
  // The explorer crosses the forward direction at 0.5 m/s, 2 m ahead; the forward beams are
  // taken half way through the 0.1 s scan, when it had moved 2.5 cm less than at the end.
  World w;
  w.laser.errors = LaserErrorParams{};
  w.laser.errors.enabled = true;
  w.laser.errors.scan_skew = true;
  w.laser.errors.echo_separation = 1000.0;
  const Pose2 start(2.0, -0.025, 0.4), end(2.0, 0.025, 0.4), mid(2.0, 0.0, 0.4);
  ScanMotion m;
  m.targets_start = {start};
  m.targets_end = {end};
  std::mt19937_64 rng(1);
  const auto skewed = simulateLaserScan(w, m, w.laser, &rng);
  w.laser.errors.scan_skew = false;
  const auto at_mid = simulateLaserScan(w, Pose2(), {mid}, w.laser, &rng);
  const auto at_end = simulateLaserScan(w, Pose2(), {end}, w.laser, &rng);
  int target_beams = 0, off_mid = 0, off_end = 0;
  for (int i = 0; i < w.laser.beams; ++i) {
    if (std::abs(beamAngle(w.laser, i)) > 0.2) continue;
    if (skewed[i] > 0 || at_mid[i] > 0) ++target_beams;
    auto differs = [&](float a, float b) { return (a > 0) != (b > 0) || std::abs(a - b) > 0.004; };
    off_mid += differs(skewed[i], at_mid[i]) ? 1 : 0;
    off_end += differs(skewed[i], at_end[i]) ? 1 : 0;
  }
  REQUIRE(target_beams > 50);
  CHECK(off_mid <= 4);                // at most the beams at its two silhouette edges
  CHECK(off_end > target_beams / 4);  // 2.5 cm sideways changes most of them
}

TEST_CASE("dropouts and spurious returns occur at their configured rates", "[sim][laser]") {
  LaserParams p = quietLaser(4096);
  p.errors.dropout = 0.02;
  p.errors.spurious = 0.01;
  std::mt19937_64 rng(8);
  // Inside a closed square every beam has a surface.
  const Segments room{{Eigen::Vector2d(-3, -3), Eigen::Vector2d(3, -3)},
                      {Eigen::Vector2d(3, -3), Eigen::Vector2d(3, 3)},
                      {Eigen::Vector2d(3, 3), Eigen::Vector2d(-3, 3)},
                      {Eigen::Vector2d(-3, 3), Eigen::Vector2d(-3, -3)}};
  const auto clean = scanOf(room, quietLaser(4096), rng);
  int beams = 0, zero = 0, spurious = 0;
  for (int k = 0; k < 20; ++k) {
    const auto r = scanOf(room, p, rng);
    for (int i = 0; i < p.beams; ++i) {
      ++beams;
      if (r[i] <= 0) {
        ++zero;
      } else if (r[i] < clean[i] - 0.01) {
        ++spurious;
      }
    }
  }
  const double n = beams;
  CHECK(zero / n == Approx(0.02).margin(4 * std::sqrt(0.02 / n)));
  // Spurious draws land in front of the wall (a few fall on it and are not seen).
  CHECK(spurious / n == Approx(0.01 * 0.98).margin(4 * std::sqrt(0.01 / n) + 0.0005));
}

TEST_CASE("angular jitter spreads ranges on an oblique wall by r tan(incidence) sigma",
          "[sim][laser]") {
  LaserParams p = quietLaser(4096);
  p.errors.angular_jitter = 0.001;
  // At bearing 60° the wall x = 2 is 4 m away and dr/dangle = r tan 60°.
  const Stats s = wallErrors(p, 2.0, deg2rad(60), deg2rad(0.3), 60);
  CHECK(s.std() == Approx(4.0 * std::tan(deg2rad(60)) * 0.001).epsilon(0.12));
}

TEST_CASE("ranges come in steps of the output resolution", "[sim][laser]") {
  LaserParams p = quietLaser(1024);
  p.errors.resolution = 0.01;
  p.errors.noise_sigma = 0.003;
  std::mt19937_64 rng(4);
  const auto r = scanOf(wallAt(3.0), p, rng);
  int seen = 0;
  for (float v : r) {
    if (v <= 0) continue;
    ++seen;
    CHECK(std::abs(v / 0.01 - std::round(v / 0.01)) < 1e-3);
  }
  CHECK(seen > 300);
}

TEST_CASE("the ideal profile gives today's scans exactly, realistic differs", "[sim][laser]") {
  World w = loadWorld("tiny");
  const World untouched = w;
  applySensorProfile(w, SensorProfile::kRealistic);
  CHECK(w.laser.errors.enabled);
  CHECK(w.timing.enabled);
  applySensorProfile(w, SensorProfile::kIdeal);
  CHECK_FALSE(w.laser.errors.enabled);
  CHECK_FALSE(w.timing.enabled);
  const Pose2 sensor(0.4, 1.0, 0.2), target(1.5, 1.0, 0.3);
  std::mt19937_64 a(3), b(3), c(3);
  const auto ideal = simulateLaserScan(w, sensor, {target}, w.laser, &a);
  CHECK(ideal == simulateLaserScan(untouched, sensor, {target}, untouched.laser, &b));
  applySensorProfile(w, SensorProfile::kRealistic);
  CHECK(simulateLaserScan(w, sensor, {target}, w.laser, &c) != ideal);
}

TEST_CASE("the laser's realistic block: a device preset, overrides and sources switched off",
          "[sim][laser]") {
  const std::string base =
      "rooms: [{name: r, polygon: [[0, 0], [4, 0], [4, 4], [0, 4]], base_station: [1, 1, 0]}]\n"
      "base: {start: [1, 1, 0]}\nexplorer: {start: [3, 3, 0]}\n";
  const World w =
      worldFromYaml(base +
                        "laser: {beams: 541, fov_deg: 270, realistic: {device: sick_lms1xx, "
                        "divergence_mrad: 2, off: [scan_skew, dropouts]}}\n",
                    "lms.yaml");
  CHECK(w.laser.beams == 541);
  CHECK(laserIncrement(w.laser) == Approx(deg2rad(0.5)));
  CHECK(laserAngleMin(w.laser) == Approx(deg2rad(-135)));
  CHECK(w.laser.errors.device == "sick_lms1xx");
  CHECK(w.laser.errors.noise_sigma == Approx(0.012));
  CHECK(w.laser.errors.divergence == Approx(0.002));
  CHECK_FALSE(w.laser.errors.scan_skew);
  CHECK(w.laser.errors.dropout == 0.0);
  CHECK_FALSE(w.laser.errors.enabled);  // the profile decides
  // Without a block: the paper's AccuRange 4000.
  const World d = worldFromYaml(base, "d.yaml");
  CHECK(d.laser.errors.device == "accurange4000");
  CHECK(d.laser.errors.resolution > 0);
  CHECK_THROWS_WITH(worldFromYaml(base + "laser: {realistic: {device: lidar9000}}\n", "x.yaml"),
                    Catch::Contains("laser.realistic.device") && Catch::Contains("lidar9000"));
  CHECK_THROWS_WITH(worldFromYaml(base + "laser: {realistic: {off: [colour]}}\n", "x.yaml"),
                    Catch::Contains("laser.realistic.off") && Catch::Contains("colour"));
  // Each source switched off alone changes its own fields and nothing else.
  auto fields = [](const LaserErrorParams& e) {
    return std::vector<double>{e.bias_sigma + e.beam_bias_sigma,
                               e.noise_sigma + e.noise_per_m + e.incidence_exponent,
                               e.divergence + e.exit_diameter,
                               e.angular_jitter,
                               e.scan_skew ? 1.0 : 0.0,
                               e.dropout,
                               e.spurious,
                               e.resolution};
  };
  const LaserErrorParams preset = laserDevicePreset("sick_lms1xx");
  const auto names = laserErrorSourceNames();
  REQUIRE(names.size() == fields(preset).size());
  for (size_t k = 0; k < names.size(); ++k) {
    LaserErrorParams e = preset;
    switchOffLaserErrorSource(e, names[k]);
    const auto before = fields(preset), after = fields(e);
    for (size_t j = 0; j < before.size(); ++j) {
      INFO(names[k] << " field " << j);
      CHECK(after[j] == (j == k ? 0.0 : before[j]));
    }
  }
  LaserErrorParams other = preset;
  CHECK_THROWS_WITH(switchOffLaserErrorSource(other, "gain"), Catch::Contains("gain"));
}
