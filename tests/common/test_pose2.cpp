#include <catch2/catch.hpp>
#include <random>

#include "common/angle.h"
#include "common/pose2.h"
#include "tests/numeric_jacobian.h"

using tether::common::Pose2;
using tether::testing::numericJacobian;

namespace {
Pose2 randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-5.0, 5.0), a(-3.1, 3.1);
  return {u(rng), u(rng), a(rng)};
}
// Angle components are wrapped, so differences near ±π are taken as wrapped differences.
Eigen::VectorXd asVec(const Pose2& p) { return p.vector(); }
}  // namespace

TEST_CASE("wrapAngle maps into the half-open interval from -pi to pi", "[angle]") {
  using tether::common::kPi;
  using tether::common::wrapAngle;
  CHECK(wrapAngle(3 * kPi) == Approx(kPi));
  CHECK(wrapAngle(-kPi) == Approx(kPi));
  CHECK(wrapAngle(0.5 + 4 * kPi) == Approx(0.5));
  CHECK(wrapAngle(-0.5 - 6 * kPi) == Approx(-0.5));
}

TEST_CASE("compose, inverse and between are consistent", "[pose2]") {
  std::mt19937 rng(1);
  for (int i = 0; i < 100; ++i) {
    const Pose2 a = randomPose(rng), b = randomPose(rng);
    const Pose2 ab = a.compose(b);
    const Pose2 back = a.between(ab);
    CHECK(tether::common::poseError(back, b).norm() < 1e-12);
    const Pose2 id = a.compose(a.inverse());
    CHECK(id.vector().norm() < 1e-12);
    const Eigen::Vector2d p(0.3, -1.2);
    CHECK((a.inverseTransformPoint(a.transformPoint(p)) - p).norm() < 1e-12);
  }
}

TEST_CASE("Pose2 Jacobians match central differences", "[pose2][jacobian]") {
  std::mt19937 rng(2);
  for (int i = 0; i < 50; ++i) {
    // Keep resulting angles away from ±π so that finite differences do not straddle the wrap.
    Pose2 a = randomPose(rng), b = randomPose(rng);
    a.theta *= 0.45;
    b.theta *= 0.45;
    Eigen::Matrix3d Ja, Jb;
    a.compose(b, &Ja, &Jb);
    auto fa = [&](const Eigen::VectorXd& v) { return asVec(Pose2::fromVector(v).compose(b)); };
    auto fb = [&](const Eigen::VectorXd& v) { return asVec(a.compose(Pose2::fromVector(v))); };
    CHECK((Ja - numericJacobian(fa, a.vector())).norm() < 1e-6);
    CHECK((Jb - numericJacobian(fb, b.vector())).norm() < 1e-6);

    Eigen::Matrix3d Ji;
    a.inverse(&Ji);
    auto fi = [&](const Eigen::VectorXd& v) { return asVec(Pose2::fromVector(v).inverse()); };
    CHECK((Ji - numericJacobian(fi, a.vector())).norm() < 1e-6);

    a.between(b, &Ja, &Jb);
    auto ga = [&](const Eigen::VectorXd& v) { return asVec(Pose2::fromVector(v).between(b)); };
    auto gb = [&](const Eigen::VectorXd& v) { return asVec(a.between(Pose2::fromVector(v))); };
    CHECK((Ja - numericJacobian(ga, a.vector())).norm() < 1e-6);
    CHECK((Jb - numericJacobian(gb, b.vector())).norm() < 1e-6);

    const Eigen::Vector2d p(1.5, -0.7);
    Eigen::Matrix<double, 2, 3> Jt;
    Eigen::Matrix2d Jp;
    a.transformPoint(p, &Jt, &Jp);
    auto ht = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      return Pose2::fromVector(v).transformPoint(p);
    };
    auto hp = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return a.transformPoint(v); };
    CHECK((Jt - numericJacobian(ht, a.vector())).norm() < 1e-6);
    CHECK((Jp - numericJacobian(hp, p)).norm() < 1e-6);

    a.inverseTransformPoint(p, &Jt, &Jp);
    auto it = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      return Pose2::fromVector(v).inverseTransformPoint(p);
    };
    auto ip = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      return a.inverseTransformPoint(v);
    };
    CHECK((Jt - numericJacobian(it, a.vector())).norm() < 1e-6);
    CHECK((Jp - numericJacobian(ip, p)).norm() < 1e-6);
  }
}
