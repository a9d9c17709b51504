#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <random>

#include "common/angle.h"
#include "features/capture_attitude.h"

using namespace tether;

namespace {

landmarks::CameraInfo camera() { return landmarks::CameraInfo::fromHfov(320, 240, 1.047); }

Eigen::Matrix3d rotation(const Eigen::Vector3d& w) {
  return Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
}

// Points 1.5-4 m in front of `cam` as it sees them, with noise_px; a fraction of wrong matches.
std::vector<features::PointSighting> sightings(const features::CameraPose& cam, int n,
                                               double noise_px, double wrong, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> depth(1.5, 4.0), u(0, 320), v(0, 240), u01(0, 1);
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<features::PointSighting> out;
  const auto k = camera();
  while (static_cast<int>(out.size()) < n) {
    const Eigen::Vector2d px(u(rng), v(rng));
    const Eigen::Vector3d ray((px.x() - k.cx) / k.fx, (px.y() - k.cy) / k.fy, 1.0);
    const Eigen::Vector3d X = cam.R.transpose() * (depth(rng) * ray - cam.t);
    Eigen::Vector2d seen = px + Eigen::Vector2d(noise(rng), noise(rng));
    if (u01(rng) < wrong) seen = {u(rng), v(rng)};
    out.push_back({X, seen});
  }
  return out;
}

}  // namespace

TEST_CASE("a capture's attitude is recovered from the points it sees", "[features]") {
  const features::CameraMount mount{0.35, 0.0};
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const features::CameraPose nominal =
        features::cameraPose(common::Pose2(0.4 * seed, 1.0, 0.7 * seed), mount);
    // Rocked by about a degree about each camera axis (x right: pitch, z forward: roll).
    const Eigen::Vector3d w = common::deg2rad(1.0) * Eigen::Vector3d(1.0, -0.4, 0.8 - 0.3 * seed);
    features::CameraPose truth = nominal;
    truth.R = rotation(w) * nominal.R;
    truth.t = -truth.R * nominal.centre();
    const auto s = sightings(truth, 120, 0.5, 0.15, seed);
    const auto r = features::refineCaptureAttitude(nominal, s, camera());
    CHECK(r.sightings == 120);
    // The correction is the rocking, to a few hundredths of a degree (0.5 px of noise at
    // 277 px focal length over 100 points, 15 % wrong matches down-weighted).
    CHECK(common::rad2deg((r.rotation - w).norm()) < 0.05);
    CHECK(Eigen::AngleAxisd(r.camera.R * truth.R.transpose()).angle() < common::deg2rad(0.05));
    CHECK((r.camera.centre() - nominal.centre()).norm() < 1e-9);  // turned about its centre
    CHECK(r.rms_before_px > 3.0);
    CHECK(r.rms_after_px < r.rms_before_px);
  }
}

TEST_CASE("a capture seeing few points keeps its pose, and a prior bounds a weak fit",
          "[features]") {
  const features::CameraMount mount{0.35, 0.0};
  const features::CameraPose nominal = features::cameraPose(common::Pose2(1, 2, 0.3), mount);
  features::CameraPose truth = nominal;
  truth.R = rotation(common::deg2rad(1.0) * Eigen::Vector3d::UnitX()) * nominal.R;
  truth.t = -truth.R * nominal.centre();
  const auto few = sightings(truth, 5, 0.3, 0.0, 3);
  const auto r = features::refineCaptureAttitude(nominal, few, camera());
  CHECK(r.rotation.norm() == 0.0);
  CHECK((r.camera.R - nominal.R).norm() == 0.0);
  // Eight points with 3 px of noise: the fit is pulled towards the nominal attitude but the
  // 1° pitch is still mostly recovered.
  const auto weak = sightings(truth, 8, 3.0, 0.0, 4);
  const auto rw = features::refineCaptureAttitude(nominal, weak, camera());
  CHECK(rw.rotation.x() == Approx(common::deg2rad(1.0)).margin(common::deg2rad(0.4)));
  CHECK(rw.rotation.norm() < common::deg2rad(2.0));
}
