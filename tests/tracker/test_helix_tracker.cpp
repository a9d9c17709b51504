#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "common/angle.h"
#include "common/param_reader.h"
#include "common/target_geometry.h"
#include "common/tracker_relation.h"
#include "sim/camera_renderer.h"
#include "sim/world.h"
#include "tracker/helix_calibration.h"
#include "tracker/helix_tracker.h"

using namespace tether;
using common::CameraIntrinsics;
using common::deg2rad;
using common::kPi;
using common::Pose2;
using tracker::HelixCalibration;
using tracker::HelixTracker;

namespace {

const sim::World& hall() {
  static const sim::World w = sim::loadWorld("hall");
  return w;
}

CameraIntrinsics intrinsicsOf(const sim::CameraModel& m) {
  const auto k = m.intrinsics();
  return {k.fx, k.fy, k.cx, k.cy};
}

const HelixTracker& shippedTracker() {
  static const HelixTracker t({}, HelixCalibration::load(HelixCalibration::defaultPath()));
  return t;
}

// The base camera's view (with the simulator's noise) of the explorer at `explorer`.
cv::Mat view(const sim::World& w, const Pose2& camera, const std::vector<Pose2>& explorers,
             std::mt19937_64& rng) {
  std::vector<sim::RobotBody> bodies;
  for (const auto& e : explorers) bodies.push_back(sim::robotBody(w.explorer, e, true));
  sim::RenderEffects fx;
  fx.noise_sigma = 2.0;
  fx.gain = 0.95;
  fx.offset = 3.0;
  return sim::renderCamera(w, camera, w.base_camera, bodies, fx, &rng);
}

// A synthetic image of a flat-fronted striped cylinder silhouette at distance d straight ahead,
// with the given stripes, a helix band consistent with body azimuth a_f facing the camera and
// a silhouette `width_scale` times the cylinder's.
cv::Mat syntheticTarget(const CameraIntrinsics& k, double cam_h, double d,
                        const std::vector<std::array<double, 2>>& stripes, double a_f,
                        double width_scale) {
  const common::HelixTarget tg;
  cv::Mat img(480, 640, CV_8U, cv::Scalar(120));
  const double half = k.fx * tg.radius / std::sqrt(d * d - tg.radius * tg.radius) * width_scale;
  for (int u = 0; u < img.cols; ++u) {
    if (std::abs(u - k.cx) > half) continue;
    const double delta = std::atan2(k.cx - u, k.fx);
    // The cylinder's depth and azimuth at this column (stretched sideways by width_scale).
    double range = d - tg.radius;
    const auto beta = HelixTracker::azimuthOffset(d, tg.radius, delta / width_scale, &range);
    const double t = range * std::cos(delta);
    const double zh = tg.helixHeightAt(a_f + (beta ? *beta : 0.0));
    for (int v = 0; v < img.rows; ++v) {
      const double z = cam_h - (v - k.cy) * t / k.fy;
      if (z < 0.28 || z > tg.top) continue;
      bool dark = std::abs(z - zh) < 0.5 * tg.helix_band;
      for (const auto& s : stripes) dark = dark || (z >= s[0] && z < s[1]);
      img.at<uint8_t>(v, u) = dark ? 20 : 200;
    }
  }
  return img;
}

struct Err {
  double pos, head;
};

Err errorOf(const tracker::TrackerDetection& d, const Pose2& truth) {
  return {(d.target.translation() - truth.translation()).norm(),
          std::abs(common::angleDiff(d.target.theta, truth.theta))};
}

std::string tempFile(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("tether_helix_" + name)).string();
}

}  // namespace

TEST_CASE("helix tracker measures distance, bearing and heading of the rendered explorer",
          "[tracker][helix]") {
  const sim::World& w = hall();
  const auto k = intrinsicsOf(w.base_camera);
  const Pose2 base = w.base_start;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double se_pos = 0, se_head = 0;
  int n = 0;
  for (double rho : {1.5, 2.5, 3.5, 4.5}) {
    for (double h = 0; h < 360; h += 45) {
      // Bearing anywhere in the free half plane ahead; the camera panned near it.
      const double bearing = 0.6 * u(rng);
      const double rel = deg2rad(h + 7.0);
      const Pose2 e(base.x + rho * std::cos(base.theta + bearing),
                    base.y + rho * std::sin(base.theta + bearing), base.theta + rel);
      const double pan = bearing + deg2rad(4.0) * u(rng);
      const cv::Mat img = view(w, base.compose(Pose2(0, 0, pan)), {e}, rng);
      const auto r = shippedTracker().detect(img, k, pan);
      INFO("rho " << rho << " heading " << h << " reason " << r.reason);
      REQUIRE(r);
      const Pose2 truth = base.between(e);
      const Err err = errorOf(*r.detection, truth);
      CHECK(err.pos < 0.12);
      CHECK(err.head < deg2rad(8.0));
      CHECK(std::abs(common::angleDiff(r.detection->triplet.phi, bearing)) < deg2rad(0.3));
      // The covariance is positive definite and of the right size.
      CHECK(r.detection->cov(0, 0) > 0);
      CHECK(std::sqrt(r.detection->cov(0, 0)) < 0.15);
      CHECK(r.detection->quality > 0.5);
      se_pos += err.pos * err.pos;
      se_head += err.head * err.head;
      ++n;
    }
  }
  CHECK(std::sqrt(se_pos / n) < 0.03);
  CHECK(std::sqrt(se_head / n) < deg2rad(3.0));
}

TEST_CASE("helix tracker heading has the sign of the relative heading, across the seam",
          "[tracker][helix]") {
  const sim::World& w = hall();
  const auto k = intrinsicsOf(w.base_camera);
  const Pose2 base = w.base_start;
  std::mt19937_64 rng(11);
  // The explorer straight ahead at 2 m: relative heading θ puts azimuth π − θ towards the base,
  // so θ = π (azimuth 0, the helix's seam) and nearby values are the hard ones.
  for (double deg : {90.0, -90.0, 175.0, 180.0, -175.0, 30.0, -30.0}) {
    const double theta = deg2rad(deg);
    const Pose2 e = base.compose(Pose2(2.0, 0.0, theta));
    const cv::Mat img = view(w, base, {e}, rng);
    const auto r = shippedTracker().detect(img, k, 0.0);
    INFO("theta " << deg << " reason " << r.reason);
    REQUIRE(r);
    CHECK(std::abs(common::angleDiff(r.detection->triplet.theta, theta)) < deg2rad(3.0));
    CHECK(std::abs(r.detection->triplet.rho - 2.0) < 0.03);
  }
}

TEST_CASE("helix tracker bearing adds the pan angle", "[tracker][helix]") {
  const sim::World& w = hall();
  const auto k = intrinsicsOf(w.base_camera);
  const Pose2 base = w.base_start;
  std::mt19937_64 rng(3);
  const Pose2 e = base.compose(Pose2(3.0 * std::cos(0.3), 3.0 * std::sin(0.3), 1.0));
  for (double pan : {0.1, 0.3, 0.5}) {
    const cv::Mat img = view(w, base.compose(Pose2(0, 0, pan)), {e}, rng);
    const auto r = shippedTracker().detect(img, k, pan);
    INFO("pan " << pan << " reason " << r.reason);
    REQUIRE(r);
    CHECK(std::abs(r.detection->triplet.phi - 0.3) < deg2rad(0.3));
    CHECK(std::abs(common::angleDiff(r.detection->triplet.theta, 1.0)) < deg2rad(4.0));
  }
}

TEST_CASE("azimuth offset on the cylinder matches direct ray casting", "[tracker][helix]") {
  const double d = 3.0, r = 0.12;
  for (double delta : {-0.035, -0.02, 0.0, 0.01, 0.03}) {
    double range = 0;
    const auto beta = HelixTracker::azimuthOffset(d, r, delta, &range);
    REQUIRE(beta);
    // Camera at the origin, centre at (d, 0): the hit point and its azimuth from the centre,
    // counter-clockwise from the direction back to the camera (π).
    const Eigen::Vector2d p = range * Eigen::Vector2d(std::cos(delta), std::sin(delta));
    CHECK(std::abs((p - Eigen::Vector2d(d, 0)).norm() - r) < 1e-9);
    const double az = std::atan2(p.y(), p.x() - d);
    CHECK(std::abs(common::angleDiff(az, kPi + *beta)) < 1e-9);
  }
  CHECK_FALSE(HelixTracker::azimuthOffset(d, r, 0.05, nullptr));  // misses the cylinder
}

TEST_CASE("helix calibration saves, loads and interpolates", "[tracker][helix]") {
  std::vector<tracker::HelixCalibrationSample> s;
  // row = fy (h - z̄) / (d - 0.1), span = fy L / (d - 0.1), two samples per distance.
  const double fy = 500, h = 0.5, zm = 0.4, L = 0.16;
  for (double d : {1.0, 1.5, 2.0, 3.0, 4.0}) {
    for (double e : {-0.01, 0.01}) {
      s.push_back({d, fy * (h - zm) / (d - 0.1) + e, fy * L / (d - 0.1) - e});
    }
  }
  const HelixCalibration c =
      HelixCalibration::fromSamples(s, 640, 480, {500, 500, 319.5, 239.5}, zm, L);
  REQUIRE(c.entries.size() == 5);
  CHECK(c.entries[2].samples == 2);
  CHECK(c.camera_height == Approx(h).margin(1e-6));
  // 1/row interpolation is exact for this model.
  const double row = fy * (h - zm) / (2.5 - 0.1);
  double slope = 0;
  const auto d = c.distanceFromRow(row, &slope);
  REQUIRE(d);
  CHECK(*d == Approx(2.5).margin(1e-9));
  CHECK(slope == Approx(-(2.5 - 0.1) / row).epsilon(1e-6));
  CHECK(c.distanceFromSpan(fy * L / (3.5 - 0.1)).value() == Approx(3.5).margin(1e-9));
  CHECK_FALSE(c.distanceFromRow(fy * (h - zm) / (5.0 - 0.1)));  // beyond the table
  CHECK_FALSE(c.distanceFromRow(1000.0));

  HelixCalibration with_sigma = c;
  common::CameraCalibration lens;
  lens.width = 640;
  lens.height = 480;
  lens.intrinsics = {501, 502, 320.5, 238.5};
  lens.distortion = {-0.25, 0.03, 0.001, -0.002, 0.1};
  lens.source = "test";
  with_sigma.lens = lens;
  with_sigma.mount = {deg2rad(0.5), deg2rad(-1.5), deg2rad(2.0)};
  with_sigma.tilt_sigma = deg2rad(1.2);
  with_sigma.entries[1].sigma_rho = 0.004;
  with_sigma.entries[1].sigma_theta = 0.02;
  const std::string f = tempFile("roundtrip.yaml");
  with_sigma.save(f);
  const HelixCalibration back = HelixCalibration::load(f);
  REQUIRE(back.entries.size() == c.entries.size());
  CHECK(back.width == 640);
  CHECK(back.intrinsics.fy == Approx(500));
  CHECK(back.camera_height == Approx(c.camera_height).epsilon(1e-6));
  for (std::size_t i = 0; i < c.entries.size(); ++i) {
    CHECK(back.entries[i].distance == Approx(c.entries[i].distance).epsilon(1e-6));
    CHECK(back.entries[i].row_px == Approx(c.entries[i].row_px).epsilon(1e-7));
    CHECK(back.entries[i].span_px == Approx(c.entries[i].span_px).epsilon(1e-7));
  }
  REQUIRE(back.lens);
  CHECK(back.lens->intrinsics.fy == Approx(502));
  CHECK(back.lens->distortion[4] == Approx(0.1));
  CHECK(back.lens->source == "test");
  CHECK(back.mount.pitch == Approx(deg2rad(-1.5)).epsilon(1e-6));
  CHECK(back.mount.roll == Approx(deg2rad(2.0)).epsilon(1e-6));
  CHECK(back.tilt_sigma == Approx(deg2rad(1.2)).epsilon(1e-4));
  CHECK(back.needsLevelling());
  CHECK_FALSE(c.needsLevelling());
  CHECK(back.entries[1].sigma_rho == Approx(0.004));
  CHECK(back.at(1.25).sigma_rho == Approx(0.002));  // interpolated halfway
  std::remove(f.c_str());
}

TEST_CASE("helix calibration rejects bad files with the file, key and value", "[tracker][helix]") {
  const HelixCalibration good = HelixCalibration::load(HelixCalibration::defaultPath());
  const std::string text = good.toYaml();
  auto expectError = [](const std::string& yaml, const std::string& what) {
    const std::string f = tempFile("bad.yaml");
    {
      std::ofstream o(f);
      o << yaml;
    }
    try {
      HelixCalibration::load(f);
      FAIL("no error for " << what);
    } catch (const common::ParamError& e) {
      const std::string m = e.what();
      INFO(m);
      CHECK(m.find(f) != std::string::npos);
      CHECK(m.find(what) != std::string::npos);
    }
    std::remove(f.c_str());
  };
  auto replaced = [&text](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto p = t.find(from);
    REQUIRE(p != std::string::npos);
    return t.replace(p, from.size(), to);
  };
  expectError(replaced("version: 2", "version: 3"), "version");
  // The realistic camera's file: its lens and mount are checked too.
  const std::string real = HelixCalibration::load(HelixCalibration::realisticPath()).toYaml();
  auto replacedReal = [&real](const std::string& from, const std::string& to) {
    std::string t = real;
    const auto p = t.find(from);
    REQUIRE(p != std::string::npos);
    return t.replace(p, from.size(), to);
  };
  expectError(replacedReal("k1: ", "k1: abc, x: "), "k1");
  expectError(replacedReal("pitch_deg: ", "pitch_deg: 45, x: "), "pitch_deg");
  expectError(replacedReal("tilt_sigma_deg: ", "tilt_sigma_deg: -"), "tilt_sigma_deg");
  expectError(replaced("format: tether_helix_calibration", "format: something_else"),
              "something_else");
  expectError(replaced("camera_height_m:", "camera_hieght_m:"), "camera_height_m");  // missing
  expectError(replaced("camera_height_m:", "colour: red\ncamera_height_m:"), "colour");
  expectError(replaced("row_px: ", "row_px: abc"), "row_px");
  expectError("format: tether_helix_calibration\nversion: 1\n", "camera");
  // Rows that do not decrease with distance.
  HelixCalibration bad = good;
  std::swap(bad.entries[3].row_px, bad.entries[4].row_px);
  expectError(bad.toYaml(), "entries[4]");
  expectError("format: [unclosed\n", "YAML");
  CHECK_THROWS_WITH(HelixCalibration::load(tempFile("does_not_exist.yaml")),
                    Catch::Contains("cannot open"));
}

TEST_CASE("helix calibration from rendered images recovers the camera height and distances",
          "[tracker][helix]") {
  const sim::World& w = hall();
  const auto k = intrinsicsOf(w.base_camera);
  const Pose2 base = w.base_start;
  const HelixTracker raw;
  std::mt19937_64 rng(5);
  std::vector<tracker::HelixCalibrationSample> samples;
  for (double d : {2.0, 2.4, 2.8}) {
    for (int i = 0; i < 4; ++i) {
      const Pose2 e = base.compose(Pose2(d * std::cos(0.05 * i), d * std::sin(0.05 * i), i));
      const auto m = raw.measurePattern(view(w, base, {e}, rng), k);
      REQUIRE(m);
      samples.push_back({d, m->row_px, m->span_px});
    }
  }
  const HelixCalibration c =
      HelixCalibration::fromSamples(samples, 640, 480, k, raw.edgeMeanHeight(), raw.edgeSpan());
  CHECK(c.camera_height == Approx(w.base_camera.height_m).margin(0.005));
  const auto m = raw.measurePattern(view(w, base, {base.compose(Pose2(2.6, 0.0, 2.0))}, rng), k);
  REQUIRE(m);
  CHECK(c.distanceFromRow(m->row_px).value() == Approx(2.6).margin(0.03));
}

TEST_CASE("helix tracker reports nothing where there is no target", "[tracker][helix]") {
  const auto k = intrinsicsOf(hall().base_camera);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (const char* name : {"hall", "lab"}) {
    const sim::World w = sim::loadWorld(name);
    const auto [lo, hi] = w.bounds();
    int views = 0;
    while (views < 12) {
      const Eigen::Vector2d p(lo.x() + (hi.x() - lo.x()) * u01(rng),
                              lo.y() + (hi.y() - lo.y()) * u01(rng));
      if (w.roomAt(p) < 0 || w.clearance(p) < 0.3 || w.insideBox(p)) continue;
      const Pose2 cam(p.x(), p.y(), 2 * kPi * u01(rng));
      const auto r = shippedTracker().detect(view(w, cam, {}, rng), k, 0.0);
      INFO(name << " view " << views << " at " << cam.x << " " << cam.y << " " << cam.theta);
      CHECK_FALSE(r);
      CHECK_FALSE(r.reason.empty());
      ++views;
    }
  }
  // Facing a wall from close by: the whole image is wall.
  const sim::World& w = hall();
  const auto r = shippedTracker().detect(view(w, Pose2(7.5, 1.0, -kPi / 2), {}, rng), k, 0.0);
  CHECK_FALSE(r);
}

TEST_CASE("helix tracker rejects stripe patterns of the wrong ratios or size", "[tracker][helix]") {
  const HelixTracker& t = shippedTracker();
  const auto& k = t.calibration()->intrinsics;
  const double h = t.calibration()->camera_height;
  const common::HelixTarget tg;
  // The right pattern, drawn synthetically, is found (the control for the cases below).
  {
    const cv::Mat img = syntheticTarget(k, h, 2.5, tg.stripes, 1.0, 1.0);
    const auto r = t.detect(img, k, 0.0);
    INFO(r.reason);
    REQUIRE(r);
    CHECK(r.detection->triplet.rho == Approx(2.5).margin(0.1));
    CHECK(std::abs(common::angleDiff(r.detection->triplet.theta, kPi - 1.0)) < deg2rad(5.0));
  }
  // Gaps 5 : 3 : 2 instead of 3 : 5 : 2.
  {
    const std::vector<std::array<double, 2>> wrong{
        {0.30, 0.32}, {0.37, 0.39}, {0.42, 0.44}, {0.46, 0.48}};
    const auto r = t.detect(syntheticTarget(k, h, 2.5, wrong, 1.0, 1.0), k, 0.0);
    CHECK_FALSE(r);
    CHECK(r.reason == "no_pattern");
  }
  // Evenly spaced stripes.
  {
    const std::vector<std::array<double, 2>> even{
        {0.30, 0.32}, {0.35, 0.37}, {0.40, 0.42}, {0.45, 0.47}};
    CHECK_FALSE(t.detect(syntheticTarget(k, h, 2.5, even, 1.0, 1.0), k, 0.0));
  }
  // Wider stripes (twice as thick, same centres).
  {
    const std::vector<std::array<double, 2>> thick{
        {0.30, 0.34}, {0.34, 0.38}, {0.41, 0.45}, {0.45, 0.49}};
    CHECK_FALSE(t.detect(syntheticTarget(k, h, 2.5, thick, 1.0, 1.0), k, 0.0));
  }
  // The right ratios on something three times as wide as the cylinder: length-to-width fails.
  {
    const auto r = t.detect(syntheticTarget(k, h, 2.5, tg.stripes, 1.0, 3.0), k, 0.0);
    CHECK_FALSE(r);
    CHECK(r.reason == "width");
  }
}

TEST_CASE("helix tracker input checks", "[tracker][helix]") {
  const HelixTracker& t = shippedTracker();
  const auto k = t.calibration()->intrinsics;
  CHECK(t.detect(cv::Mat(), k, 0.0).reason == "bad_image");
  CHECK(t.detect(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0)), k, 0.0).reason == "bad_image");
  CHECK(t.detect(cv::Mat(240, 320, CV_8U, cv::Scalar(0)), k, 0.0).reason == "camera_mismatch");
  CameraIntrinsics other = k;
  other.fx *= 1.1;
  CHECK(t.detect(cv::Mat(480, 640, CV_8U, cv::Scalar(0)), other, 0.0).reason == "camera_mismatch");
  CHECK(HelixTracker().detect(cv::Mat(480, 640, CV_8U, cv::Scalar(0)), k, 0.0).reason ==
        "not_calibrated");
  CHECK(t.detect(cv::Mat(480, 640, CV_8U, cv::Scalar(90)), k, 0.0).reason == "no_pattern");
}

TEST_CASE("helix tracker parameters are read strictly", "[tracker][helix]") {
  auto r = common::ParamReader::fromString("min_columns: 7\nmax_edge_residual: 0.6\n", "p.yaml");
  tracker::HelixTrackerParams p;
  p.read(r);
  r.finish();
  CHECK(p.min_columns == 7);
  CHECK(p.max_edge_residual == Approx(0.6));
  auto bad = common::ParamReader::fromString("min_colums: 7\n", "p.yaml");
  tracker::HelixTrackerParams q;
  q.read(bad);
  CHECK_THROWS_WITH(bad.finish(), Catch::Contains("min_colums"));
}
