#include <catch2/catch.hpp>
#include <random>

#include "common/angle.h"
#include "features/pose_solvers.h"

using namespace tether;

namespace {

landmarks::CameraInfo camera() { return landmarks::CameraInfo::fromHfov(320, 240, 1.047); }

// Points on walls 1.5-4 m ahead of `truth`, seen with `noise_px`; a fraction replaced by
// random image points (wrong matches).
std::vector<features::Correspondence> synthetic(const common::Pose2& truth,
                                                const features::CameraMount& mount, int n,
                                                double outliers, double noise_px, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> depth(1.5, 4.0), side(-1.0, 1.0), z(0.0, 1.8),
      u01(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_px);
  const auto cam = features::cameraPose(truth, mount);
  std::vector<features::Correspondence> cs;
  while (static_cast<int>(cs.size()) < n) {
    const double d = depth(rng), s = side(rng) * d * 0.5;
    const Eigen::Vector3d X(truth.x + d * std::cos(truth.theta) + s * std::sin(truth.theta),
                            truth.y + d * std::sin(truth.theta) - s * std::cos(truth.theta),
                            z(rng));
    const auto uv = features::projectCamera(cam.toCamera(X), camera());
    if (!uv || uv->x() < 0 || uv->y() < 0 || uv->x() > 319 || uv->y() > 239) continue;
    if (u01(rng) < outliers)
      cs.push_back({X, {320 * u01(rng), 240 * u01(rng)}});
    else
      cs.push_back({X, *uv + Eigen::Vector2d(noise(rng), noise(rng))});
  }
  return cs;
}

}  // namespace

TEST_CASE("the planar 2-point RANSAC recovers the pose among wrong matches", "[features]") {
  const features::CameraMount mount{0.35, 0.0};
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const common::Pose2 truth(1.0 + 0.3 * seed, 0.5, 0.4 * seed);
    const auto cs = synthetic(truth, mount, 80, 0.4, 0.5, seed);
    features::RansacParams p;
    p.seed = seed;
    const auto s = features::solvePlanarRansac(cs, mount, camera(), p);
    REQUIRE(s.ok);
    const Eigen::Vector3d e = common::poseError(s.pose, truth);
    CHECK(e.head<2>().norm() < 0.01);
    CHECK(std::abs(common::rad2deg(e.z())) < 0.2);
    CHECK(s.inliers.size() >= 40);  // ~48 right matches
    CHECK(s.rms_px < 1.0);
    // The covariance is of the size of the error: positive, a few mm.
    CHECK(std::sqrt(s.covariance(0, 0)) > 1e-4);
    CHECK(std::sqrt(s.covariance(0, 0)) < 0.02);
    // A hint 60° off excludes the right pose.
    p.heading_hint = truth.theta + common::deg2rad(60.0);
    const auto off = features::solvePlanarRansac(cs, mount, camera(), p);
    CHECK((!off.ok || common::poseError(off.pose, truth).head<2>().norm() > 0.1 ||
           off.inliers.size() < 15));
  }
}

TEST_CASE("P3P in RANSAC recovers the pose and reads it onto the plane", "[features]") {
  const features::CameraMount mount{0.35, 0.0};
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const common::Pose2 truth(-0.5, 0.2 * seed, -0.3 * seed);
    const auto cs = synthetic(truth, mount, 80, 0.4, 0.5, 10 + seed);
    features::RansacParams p;
    p.seed = seed;
    const auto s = features::solveP3pRansac(cs, mount, camera(), p);
    REQUIRE(s.ok);
    REQUIRE(s.six_dof);
    const Eigen::Vector3d e = common::poseError(s.pose, truth);
    CHECK(e.head<2>().norm() < 0.03);
    CHECK(std::abs(common::rad2deg(e.z())) < 0.5);
    CHECK(std::abs(s.six_dof->height_error_m) < 0.03);
    CHECK(std::abs(common::rad2deg(s.six_dof->roll_rad)) < 0.5);
    CHECK(s.inliers.size() >= 40);
  }
}

TEST_CASE("refinement is exact on exact correspondences", "[features]") {
  const features::CameraMount mount{0.35, common::deg2rad(3.0)};
  const common::Pose2 truth(2.0, 1.0, 1.0);
  const auto cs = synthetic(truth, mount, 30, 0.0, 0.0, 7);
  std::vector<int> all(cs.size());
  for (size_t k = 0; k < cs.size(); ++k) all[k] = static_cast<int>(k);
  double rms = 1.0;
  const auto p = features::refinePlanar(common::Pose2(2.05, 0.96, 1.03), cs, all, mount, camera(),
                                        nullptr, &rms);
  CHECK(common::poseError(p, truth).norm() < 1e-5);
  CHECK(rms < 1e-3);
}

TEST_CASE("the planar solver with the attitude free recovers a rocking camera's pose",
          "[features]") {
  const features::CameraMount mount{0.35, 0.0};
  // The camera pitched 1.2° down and rolled 0.8° beyond its mount (a robot rocking).
  const features::CameraMount rocked{0.35, common::deg2rad(-1.2)};
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const common::Pose2 truth(0.5 * seed, 1.0, 0.5 * seed);
    auto cam = features::cameraPose(truth, rocked);
    const double r = common::deg2rad(0.8);
    Eigen::Matrix3d roll;
    roll << std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r), 0, 0, 0, 1;
    cam.R = roll * cam.R;
    cam.t = roll * cam.t;
    // Correspondences as seen by the rocked camera (the generator's points, reprojected).
    auto cs = synthetic(truth, mount, 80, 0.3, 0.3, 20 + seed);
    std::vector<features::Correspondence> seen;
    for (const auto& c : cs) {
      const auto level =
          features::projectCamera(features::cameraPose(truth, mount).toCamera(c.point), camera());
      const auto uv = features::projectCamera(cam.toCamera(c.point), camera());
      if (!uv || !level) continue;
      // Keep the generator's noise or its wrong match, moved as the rocking moves the point.
      seen.push_back({c.point, c.uv + (*uv - *level)});
    }
    features::RansacParams p;
    p.seed = seed;
    p.estimate_attitude = true;
    const auto s = features::solvePlanarRansac(seen, mount, camera(), p);
    REQUIRE(s.ok);
    REQUIRE(s.six_dof);
    CHECK(common::poseError(s.pose, truth).head<2>().norm() < 0.02);
    CHECK(common::rad2deg(s.six_dof->tilt_error_rad) == Approx(-1.2).margin(0.15));
    // The roll as planarFromCamera reads it from the same camera.
    const double read = features::planarFromCamera(cam, mount).roll_rad;
    CHECK(s.six_dof->roll_rad == Approx(read).margin(common::deg2rad(0.15)));
    CHECK(std::abs(common::rad2deg(read)) == Approx(0.8).margin(0.01));
    CHECK(s.rms_px < 1.0);
    // With the attitude fixed at the mount's, the same views leave pixels of error.
    p.estimate_attitude = false;
    const auto fixed = features::solvePlanarRansac(seen, mount, camera(), p);
    CHECK((!fixed.ok || fixed.rms_px > s.rms_px + 0.3));
  }
}
