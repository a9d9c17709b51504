// The helix tracker with a real camera: the simulator's realistic base camera (lens distortion,
// principal point offset, mount error, rocking floor, vignetting, exposure, JPEG, rolling
// shutter), levelled with the calibration tether-calibrate-helix made of it
// (tracker/helix_calibration_realistic.yaml), and the mount calibration on its own.
#include <catch2/catch.hpp>
#include <cmath>
#include <optional>
#include <random>
#include <sstream>
#include <vector>

#include "common/angle.h"
#include "common/tracker_relation.h"
#include "sim/camera_renderer.h"
#include "sim/chessboard_views.h"
#include "sim/sensor_profile.h"
#include "sim/world.h"
#include "tracker/helix_calibration.h"
#include "tracker/helix_levelling.h"
#include "tracker/helix_mount_fit.h"
#include "tracker/helix_tracker.h"

using namespace tether;
using common::deg2rad;
using common::Pose2;
using common::rad2deg;

namespace {

sim::World realisticHall() {
  sim::World w = sim::loadWorld("hall");
  sim::applySensorProfile(w, sim::SensorProfile::kRealistic);
  return w;
}

cv::Mat view(const sim::World& w, const Pose2& camera, const std::vector<Pose2>& explorers,
             std::mt19937_64& rng) {
  std::vector<sim::RobotBody> bodies;
  for (const auto& e : explorers) bodies.push_back(sim::robotBody(w.explorer, e, true));
  std::normal_distribution<double> n(0.0, 1.0);
  sim::RenderEffects fx;
  fx.noise_sigma = 2.0;
  fx.gain = std::clamp(1.0 + 0.08 * n(rng), 0.6, 1.4);
  fx.offset = 6.0 * n(rng);
  return sim::renderCamera(w, camera, w.base_camera, bodies, fx, &rng);
}

// The explorer at distance rho and bearing `bearing` (from the base's heading) if the whole
// cylinder is in view from the base.
std::optional<Pose2> explorerAt(const sim::World& w, const Pose2& base, double rho, double bearing,
                                double heading) {
  const Eigen::Vector2d dir(std::cos(base.theta + bearing), std::sin(base.theta + bearing));
  const Eigen::Vector2d side(-dir.y(), dir.x());
  const Eigen::Vector2d p = base.translation() + rho * dir;
  const double r = w.explorer.radius;
  if (w.roomAt(p) < 0 || w.clearance(p) < r + 0.05 || w.insideBox(p)) return std::nullopt;
  if (!w.lineOfSight(base.translation(), p + r * side) ||
      !w.lineOfSight(base.translation(), p - r * side)) {
    return std::nullopt;
  }
  return Pose2(p.x(), p.y(), heading);
}

}  // namespace

TEST_CASE("the mount calibration recovers a known mount error under rocking",
          "[tracker][helix][realistic]") {
  sim::World w = realisticHall();
  auto& e = w.base_camera.errors;
  // A known mount rotation and height error; the floor level here (its slope would add to the
  // mount, as it does where a user calibrates), the robot still rocking from image to image.
  // The mount's sideways offsets are left out: the fit does not model them.
  e.mount = {0.0, 0.0, 0.012, deg2rad(1.5), deg2rad(-1.2), deg2rad(0.8)};
  e.rocking.floor_tilt = 0.0;
  REQUIRE(e.rocking.per_image > 0.0);
  const auto k = w.base_camera.intrinsics();
  const common::CameraCalibration lens = sim::trueCalibration(w.base_camera);
  const tracker::HelixLevelling undistort(lens, {}, k, w.base_camera.width, w.base_camera.height);
  const tracker::HelixTracker raw;
  const Pose2 base = w.base_start;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ud(1.5, 4.0), ub(-0.2, 0.2), uh(-3.1, 3.1);
  std::vector<tracker::HelixMountObservation> obs;
  int tried = 0;
  while (obs.size() < 100 && tried < 400) {
    ++tried;
    const double rho = ud(rng), bearing = ub(rng);
    const auto ex = explorerAt(w, base, rho, bearing, uh(rng));
    if (!ex) continue;
    const auto m = raw.measurePattern(undistort(view(w, base, {*ex}, rng)), k);
    if (!m) continue;
    obs.push_back({rho, bearing, m->bearing, m->row_px, m->row_slope});
  }
  REQUIRE(obs.size() >= 80);
  const auto fit = tracker::fitHelixMount(obs, k, raw.edgeMeanHeight(), raw.params().target.radius,
                                          raw.params().central_fraction, 0.5);
  INFO("yaw " << rad2deg(fit.mount.yaw) << " pitch " << rad2deg(fit.mount.pitch) << " roll "
              << rad2deg(fit.mount.roll) << " height " << fit.camera_height << " tilt rms "
              << rad2deg(fit.rms_row_rad) << " roll rms " << rad2deg(fit.rms_slope_rad));
  // 100 views rocking by 0.6 deg (RMS per axis) leave about 0.06 deg of noise per angle.
  CHECK(rad2deg(fit.mount.yaw) == Approx(1.5).margin(0.1));
  CHECK(rad2deg(fit.mount.pitch) == Approx(-1.2).margin(0.25));
  CHECK(rad2deg(fit.mount.roll) == Approx(0.8).margin(0.25));
  CHECK(fit.camera_height == Approx(w.base_camera.height_m + 0.012).margin(0.01));
  // The residual scatter is the rocking's (0.6 deg per axis), not a misfit.
  CHECK(rad2deg(fit.rms_row_rad) == Approx(0.6).margin(0.25));
}

TEST_CASE("levelling undoes a known mount rotation", "[tracker][helix][realistic]") {
  // A point seen by the rotated camera lands, after levelling, where the level camera sees it.
  const tracker::HelixMount m{deg2rad(2.0), deg2rad(-1.5), deg2rad(1.0)};
  const cv::Matx33d r = tracker::levelFromCamera(m);
  CHECK(cv::norm(r * r.t() - cv::Matx33d::eye()) < 1e-12);
  sim::CameraModel cam;
  cam.width = 640;
  cam.height = 480;
  cam.height_m = 0.5;
  cam.errors.mount.yaw = m.yaw;
  cam.errors.mount.pitch = m.pitch;
  cam.errors.mount.roll = m.roll;
  const Pose2 at(0, 0, 0.0);
  const auto true_pose = sim::trueCameraPose(at, cam);
  const auto nominal = sim::nominalCameraPose(at, cam);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(3, 0.4, 0.3), Eigen::Vector3d(2, -0.5, 0.8)}) {
    const Eigen::Vector3d c = true_pose.rotation.transpose() * (p - true_pose.position);
    const Eigen::Vector3d l = nominal.rotation.transpose() * (p - nominal.position);
    const cv::Vec3d lv = r * cv::Vec3d(c.x(), c.y(), c.z());
    CHECK(lv[0] / lv[2] == Approx(l.x() / l.z()).margin(1e-9));
    CHECK(lv[1] / lv[2] == Approx(l.y() / l.z()).margin(1e-9));
  }
}

TEST_CASE("helix tracker holds under the realistic profile with its calibration",
          "[tracker][helix][realistic]") {
  const sim::World w = realisticHall();
  const auto cal = tracker::HelixCalibration::load(tracker::HelixCalibration::realisticPath());
  REQUIRE(cal.lens);
  const tracker::HelixTracker tracker({}, cal);
  const auto k = w.base_camera.intrinsics();
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> ud(1.5, 4.5), ub(-0.5, 0.5), uh(-3.14, 3.14);
  std::normal_distribution<double> n(0.0, 1.0);
  // Three stations on different spots of the rocking floor (the calibration was made at one).
  const Pose2 s0 = w.base_start;
  const std::vector<Pose2> stations = {s0, s0.compose(Pose2(0.0, 0.6, 0.0)),
                                       s0.compose(Pose2(0.0, -0.6, 0.0))};
  int frames = 0, detected = 0, within = 0, wrong = 0;
  std::ostringstream wrong_text;
  double se_pos = 0, se_head = 0;
  for (const Pose2& base : stations) {
    int here = 0;
    for (int tries = 0; here < 30 && tries < 300; ++tries) {
      const double bearing = ub(rng);
      const auto ex = explorerAt(w, base, ud(rng), bearing, uh(rng));
      if (!ex) continue;
      ++here;
      ++frames;
      const double pan = bearing + deg2rad(3.0) * n(rng);
      const auto r = tracker.detect(view(w, base.compose(Pose2(0, 0, pan)), {*ex}, rng), k, pan);
      if (!r) continue;
      ++detected;
      const Pose2 truth = base.between(*ex);
      const double ep = (r.detection->target.translation() - truth.translation()).norm();
      const double eh = std::abs(common::angleDiff(r.detection->target.theta, truth.theta));
      CHECK(ep <= 0.15);
      se_pos += ep * ep;  // every detection counts, the wrong ones too
      se_head += eh * eh;
      if (ep > 0.15 || eh > deg2rad(10.0)) {
        ++wrong;
        wrong_text << " [rho " << truth.translation().norm() << " m: " << 100 * ep << " cm, "
                   << rad2deg(eh) << " deg]";
        continue;
      }
      if (ep <= 0.10 && eh <= deg2rad(10.0)) ++within;
    }
  }
  REQUIRE(frames >= 80);
  const double n_ok = std::max(1, detected);
  INFO("frames " << frames << " detected " << detected << " wrong " << wrong << " position RMS "
                 << 100 * std::sqrt(se_pos / n_ok) << " cm, heading RMS "
                 << rad2deg(std::sqrt(se_head / n_ok)) << " deg; wrong:" << wrong_text.str());
  // The targets are RMS figures (5 cm, 5 deg over 1.5-4.5 m); at least 90 % of the frames give
  // a detection within 10 cm and 10 deg. Far off the span's noise (about 0.3 px of 20 at
  // 4.5 m, 1.5 %) times the band's height above the stripes makes a rare heading beyond 10 deg:
  // at most 3 % here, and never a position beyond 15 cm.
  CHECK(within >= 0.9 * frames);
  CHECK(wrong <= 0.03 * frames);
  CHECK(std::sqrt(se_pos / n_ok) <= 0.05);
  CHECK(std::sqrt(se_head / n_ok) <= deg2rad(5.0));

  // Views without the explorer, from random places of the hall and the lab: nothing.
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (const char* name : {"hall", "lab"}) {
    sim::World v = sim::loadWorld(name);
    sim::applySensorProfile(v, sim::SensorProfile::kRealistic);
    const auto [lo, hi] = v.bounds();
    int views = 0;
    while (views < 25) {
      const Eigen::Vector2d p(lo.x() + (hi.x() - lo.x()) * u01(rng),
                              lo.y() + (hi.y() - lo.y()) * u01(rng));
      if (v.roomAt(p) < 0 || v.clearance(p) < 0.3 || v.insideBox(p)) continue;
      const Pose2 cam(p.x(), p.y(), 2 * common::kPi * u01(rng));
      const auto r = tracker.detect(view(v, cam, {}, rng), k, 0.0);
      INFO(name << " view at " << cam.x << " " << cam.y << " " << cam.theta);
      CHECK_FALSE(r);
      ++views;
    }
  }
}
