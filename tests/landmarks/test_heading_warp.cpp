#include <catch2/catch.hpp>
#include <cmath>

#include "common/angle.h"
#include "landmarks/heading_warp.h"
#include "landmarks/landmark_map.h"
#include "sim/camera_renderer.h"

using namespace tether::landmarks;
using tether::common::Pose2;

TEST_CASE("turning the camera moves pixels as the pinhole projection does", "[heading_warp]") {
  tether::sim::CameraModel model;  // 320x240, 60 deg
  const CameraInfo cam = CameraInfo::of(model.width, model.height, model.intrinsics());
  const Pose2 pose(1.0, 2.0, 0.3);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(4.0, 2.5, 1.2), Eigen::Vector3d(3.5, 3.4, 0.1),
                                   Eigen::Vector3d(5.0, 1.0, 0.8)}) {
    for (double d : {-0.2, -0.03, 0.05, 0.25}) {
      const auto a = tether::sim::projectPoint(pose, model, p);
      const auto b = tether::sim::projectPoint(Pose2(pose.x, pose.y, pose.theta + d), model, p);
      REQUIRE(a);
      REQUIRE(b);
      const Eigen::Vector2d w = warpPixelByTurn(*a, d, cam);
      INFO("turn " << d << " point " << p.transpose());
      CHECK((w - *b).norm() < 1e-6);
      CHECK((warpPixelByTurn(w, -d, cam) - *a).norm() < 1e-6);
    }
  }
}

TEST_CASE("heading warp Jacobians match numerical derivatives", "[heading_warp]") {
  const CameraInfo cam = CameraInfo::fromHfov(320, 240, tether::common::deg2rad(60));
  const Eigen::Vector2d uv(250.3, 40.7);
  const double d = 0.17, h = 1e-6;
  Eigen::Matrix2d J;
  Eigen::Vector2d Jt;
  warpPixelByTurn(uv, d, cam, &J, &Jt);
  for (int c = 0; c < 2; ++c) {
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    e(c) = h;
    const Eigen::Vector2d num =
        (warpPixelByTurn(uv + e, d, cam) - warpPixelByTurn(uv - e, d, cam)) / (2 * h);
    CHECK((num - J.col(c)).norm() < 1e-6);
  }
  const Eigen::Vector2d numt =
      (warpPixelByTurn(uv, d + h, cam) - warpPixelByTurn(uv, d - h, cam)) / (2 * h);
  CHECK((numt - Jt).norm() < 1e-4);
  CHECK(Jt.x() > 200.0);  // turning left moves the scene right by about fx per radian
  CHECK_THROWS_AS(warpPixelByTurn(uv, 2.0, cam), std::domain_error);
}

TEST_CASE("a landmark model's pose Jacobian matches a numerical derivative", "[landmark_map]") {
  Eigen::MatrixXd X(9, 2), Z(9, 2);
  for (int i = 0; i < 9; ++i) {
    X.row(i) << i % 3, i / 3;
    Z.row(i) << 100 + 20 * std::sin(i), 80 + 5 * i;
  }
  LandmarkModel m;
  m.rbf = RbfModel::fit(X, Z, 1.1, 1e-2);
  m.camera = CameraInfo::fromHfov(320, 240, tether::common::deg2rad(60));
  m.reference_theta = 1.5;
  const Eigen::Vector3d pose(0.7, 1.2, 1.58);
  Eigen::Matrix<double, 2, 3> J;
  const Eigen::Vector2d uv = m.predict(pose.x(), pose.y(), pose.z(), &J);
  // At the reference heading the two predictions agree.
  CHECK((m.predict(0.7, 1.2, 1.5, nullptr) - m.predict(0.7, 1.2)).norm() < 1e-12);
  CHECK((uv - m.predict(0.7, 1.2)).norm() > 10.0);  // 0.08 rad of turn moves it ~22 px
  const double h = 1e-6;
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e(c) = h;
    const Eigen::Vector3d p = pose + e, q = pose - e;
    const Eigen::Vector2d num =
        (m.predict(p.x(), p.y(), p.z(), nullptr) - m.predict(q.x(), q.y(), q.z(), nullptr)) /
        (2 * h);
    INFO("column " << c);
    CHECK((num - J.col(c)).norm() < 1e-4 * (1.0 + num.norm()));
  }
  CHECK(m.distanceToSupport(0.0, 0.0) == Approx(0.0).margin(1e-12));
  CHECK(m.distanceToSupport(-1.0, 0.0) == Approx(1.0));
}
