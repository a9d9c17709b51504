#include <catch2/catch.hpp>

#include "common/angle.h"
#include "fusion/odometry_noise.h"
#include "fusion/range_bearing.h"
#include "tests/numeric_jacobian.h"

using namespace tether;
using common::Pose2;

TEST_CASE("range-bearing prediction and its Jacobians", "[fusion][range_bearing]") {
  const Pose2 o(1.0, -2.0, 0.7);
  const Eigen::Vector2d p(4.0, 1.5);
  Eigen::Matrix<double, 2, 3> Jo;
  Eigen::Matrix2d Jp;
  const Eigen::Vector2d h = fusion::predictRangeBearing(o, p, &Jo, &Jp);
  CHECK(h.x() == Approx(std::hypot(3.0, 3.5)));
  CHECK(h.y() == Approx(common::wrapAngle(std::atan2(3.5, 3.0) - 0.7)));
  const auto fo = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    return fusion::predictRangeBearing(Pose2(v(0), v(1), v(2)), p);
  };
  const auto fp = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    return fusion::predictRangeBearing(o, Eigen::Vector2d(v(0), v(1)));
  };
  CHECK((testing::numericJacobian(fo, o.vector()) - Jo).norm() < 1e-7);
  CHECK((testing::numericJacobian(fp, p) - Jp).norm() < 1e-7);
  CHECK_THROWS(fusion::predictRangeBearing(o, o.translation()));
}

TEST_CASE("residual wraps the bearing", "[fusion][range_bearing]") {
  const Eigen::Vector2d r = fusion::rangeBearingResidual({2.0, 3.1}, Eigen::Vector2d(1.5, -3.1));
  CHECK(r.x() == Approx(0.5));
  CHECK(r.y() == Approx(6.2 - 2 * common::kPi));
}

TEST_CASE("odometry noise does not depend on the odometry rate", "[fusion][odometry]") {
  fusion::OdometryNoise n;
  n.floor_variance = 0.0;
  const Eigen::Matrix3d whole = n.incrementCovariance(Pose2(0.2, 0.0, 0.1));
  const Eigen::Matrix3d half = n.incrementCovariance(Pose2(0.1, 0.0, 0.05));
  CHECK((whole - 2.0 * half).norm() < 1e-15);
  CHECK(whole(0, 0) > 0.0);
  CHECK(whole(2, 2) > n.incrementCovariance(Pose2(0.2, 0.0, 0.0))(2, 2));
}
