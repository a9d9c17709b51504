#include <catch2/catch.hpp>

#include "common/angle.h"
#include "features/camera_geometry.h"
#include "learning/landmark_tracker.h"

using namespace tether;
using features::CameraMount;

namespace {
landmarks::CameraInfo camera() { return landmarks::CameraInfo::fromHfov(320, 240, 1.047); }
}  // namespace

TEST_CASE("the camera looks along the heading, u to the right, v down", "[features]") {
  const CameraMount mount{0.35, 0.0};
  const auto cam = features::cameraPose(common::Pose2(1.0, 2.0, common::kPi / 2), mount);
  // Straight ahead (+y in the world) at the camera's height: the principal point.
  auto uv = features::projectCamera(cam.toCamera({1.0, 4.0, 0.35}), camera());
  REQUIRE(uv);
  CHECK(uv->x() == Approx(camera().cx));
  CHECK(uv->y() == Approx(camera().cy));
  // To the robot's right (+x when looking +y) is right in the image; above is up.
  uv = features::projectCamera(cam.toCamera({1.5, 4.0, 0.85}), camera());
  REQUIRE(uv);
  CHECK(uv->x() > camera().cx + 10);
  CHECK(uv->y() < camera().cy - 10);
  CHECK_FALSE(features::projectCamera(cam.toCamera({1.0, 1.0, 0.35}), camera()));  // behind
  CHECK((cam.centre() - Eigen::Vector3d(1.0, 2.0, 0.35)).norm() < 1e-12);
}

TEST_CASE("the camera pose agrees with the landmark tracker's epipolar geometry", "[features]") {
  // A point seen from one pose lies, from another, on the epipolar segment the landmark code
  // computes from the two robot poses: both use the same camera convention.
  const CameraMount mount{0.0, 0.0};
  const common::Pose2 a(0.5, 0.5, 0.3), b(0.8, 0.4, 0.45);
  const Eigen::Vector3d X(3.0, 1.6, 0.4);
  const auto ua = features::projectCamera(features::cameraPose(a, mount).toCamera(X), camera());
  const auto ub = features::projectCamera(features::cameraPose(b, mount).toCamera(X), camera());
  REQUIRE(ua);
  REQUIRE(ub);
  Eigen::Vector2d far, near;
  REQUIRE(learning::epipolarSegment(*ua, a.translation(), a.theta, b.translation(), b.theta,
                                    camera(), 0.3, &far, &near));
  const Eigen::Vector2d d = (near - far).normalized();
  const Eigen::Vector2d r = *ub - far;
  CHECK(std::abs(d.x() * r.y() - d.y() * r.x()) < 1e-6);  // on the line
  CHECK(r.dot(d) > 0.0);
  CHECK(r.norm() < (near - far).norm());  // between depth infinity and 0.3 m
}

TEST_CASE("a 6-DoF camera pose is read back onto the plane with its residual", "[features]") {
  const CameraMount mount{0.35, common::deg2rad(2.0)};
  const common::Pose2 p(1.2, -0.4, 2.5);
  auto cam = features::cameraPose(p, mount);
  auto r = features::planarFromCamera(cam, mount);
  CHECK(common::poseError(r.pose, p).norm() < 1e-12);
  CHECK(std::abs(r.height_error_m) < 1e-12);
  CHECK(std::abs(r.tilt_error_rad) < 1e-12);
  CHECK(std::abs(r.roll_rad) < 1e-12);
  // The same camera 3 cm higher and tilted 1° more.
  const CameraMount other{0.38, common::deg2rad(3.0)};
  r = features::planarFromCamera(features::cameraPose(p, other), mount);
  CHECK(r.height_error_m == Approx(0.03));
  CHECK(common::rad2deg(r.tilt_error_rad) == Approx(1.0));
  CHECK(common::poseError(r.pose, p).norm() < 1e-12);
}
