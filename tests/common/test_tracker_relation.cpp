#include <Eigen/Cholesky>
#include <catch2/catch.hpp>
#include <random>

#include "common/angle.h"
#include "common/tracker_relation.h"
#include "tests/numeric_jacobian.h"

using namespace tether::common;
using tether::testing::numericJacobian;

namespace {
Pose2 randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-6.0, 6.0), a(-3.1, 3.1);
  return {u(rng), u(rng), a(rng)};
}
TrackerTriplet randomTriplet(std::mt19937& rng) {
  std::uniform_real_distribution<double> r(0.5, 12.0), a(-3.1, 3.1);
  return {r(rng), a(rng), a(rng)};
}
Eigen::VectorXd tripletVec(const TrackerTriplet& t) { return t.vector(); }
TrackerTriplet fromVec(const Eigen::VectorXd& v) { return {v(0), v(1), v(2)}; }
}  // namespace

TEST_CASE("eq. 1.1 follows the definitions of section 1.4.1", "[tracker_relation]") {
  // Base at the origin facing +y; explorer 2 m straight ahead, facing -x.
  const Pose2 base(0, 0, kPi / 2);
  const TrackerTriplet t{2.0, 0.0, kPi / 2};
  const Pose2 m = explorerFromBase(base, t);
  CHECK(m.x == Approx(0.0).margin(1e-12));
  CHECK(m.y == Approx(2.0));
  CHECK(std::abs(angleDiff(m.theta, kPi)) < 1e-12);
}

TEST_CASE("the paper's typeset form of eq. 1.1 agrees under its reading of the symbols",
          "[tracker_relation]") {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Pose2 s = randomPose(rng), m = randomPose(rng);
    const TrackerTriplet t = tripletBetween(s, m);
    // Paper: θ̂ = bearing of m from s, φ̂ = bearing of s seen from m.
    const double theta_hat = t.phi;
    const double phi_hat = angleDiff(std::atan2(s.y - m.y, s.x - m.x), m.theta);
    const double paper_theta_m = kPi + s.theta + theta_hat - phi_hat;
    CHECK(std::abs(angleDiff(paper_theta_m, m.theta)) < 1e-9);
    CHECK(s.x + t.rho * std::cos(s.theta + theta_hat) == Approx(m.x).margin(1e-9));
  }
}

TEST_CASE("explorer from base and back is the identity", "[tracker_relation]") {
  std::mt19937 rng(4);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 base = randomPose(rng);
    const TrackerTriplet t = randomTriplet(rng);
    const Pose2 m = explorerFromBase(base, t);
    const Pose2 back = baseFromExplorer(m, t);
    CHECK(poseError(back, base).norm() < 1e-9);
    const TrackerTriplet t2 = tripletBetween(base, m);
    CHECK(t2.rho == Approx(t.rho).epsilon(1e-12));
    CHECK(std::abs(angleDiff(t2.phi, t.phi)) < 1e-9);
    CHECK(std::abs(angleDiff(t2.theta, t.theta)) < 1e-9);
  }
}

TEST_CASE("eq. 1.1 Jacobians match central differences", "[tracker_relation][jacobian]") {
  std::mt19937 rng(5);
  for (int i = 0; i < 50; ++i) {
    Pose2 base = randomPose(rng);
    base.theta *= 0.3;
    TrackerTriplet t = randomTriplet(rng);
    t.phi *= 0.3;
    t.theta *= 0.3;
    Eigen::Matrix3d Jb, Jt;
    const Pose2 m = explorerFromBase(base, t, &Jb, &Jt);
    auto fb = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      return explorerFromBase(Pose2::fromVector(v), t).vector();
    };
    auto ft = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      return explorerFromBase(base, fromVec(v)).vector();
    };
    CHECK((Jb - numericJacobian(fb, base.vector())).norm() < 1e-5);
    CHECK((Jt - numericJacobian(ft, tripletVec(t))).norm() < 1e-5);

    Eigen::Matrix3d Je, Jt2;
    baseFromExplorer(m, t, &Je, &Jt2);
    auto ge = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      return baseFromExplorer(Pose2::fromVector(v), t).vector();
    };
    auto gt = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      return baseFromExplorer(m, fromVec(v)).vector();
    };
    CHECK((Je - numericJacobian(ge, m.vector())).norm() < 1e-5);
    CHECK((Jt2 - numericJacobian(gt, tripletVec(t))).norm() < 1e-5);
  }
}

TEST_CASE("eq. 1.1 covariance propagation matches Monte Carlo", "[tracker_relation][covariance]") {
  std::mt19937 rng(6);
  PoseWithCovariance base;
  base.pose = Pose2(1.0, -2.0, 0.4);
  base.cov = Eigen::Vector3d(0.02 * 0.02, 0.03 * 0.03, 0.01 * 0.01).asDiagonal();
  base.cov(0, 1) = base.cov(1, 0) = 0.5 * 0.02 * 0.03;
  const TrackerTriplet t{6.0, 0.7, -1.1};
  Eigen::Matrix3d tcov = Eigen::Vector3d(0.005 * 0.005, 0.002 * 0.002, 0.01 * 0.01).asDiagonal();

  const PoseWithCovariance predicted = explorerFromBase(base, t, tcov);

  const Eigen::Matrix3d Lb = base.cov.llt().matrixL(), Lt = tcov.llt().matrixL();
  std::normal_distribution<double> n(0.0, 1.0);
  const int N = 10000;
  std::vector<Eigen::Vector3d> samples;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < N; ++i) {
    const Eigen::Vector3d eb = Lb * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Eigen::Vector3d et = Lt * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Pose2 b = Pose2::fromVector(base.pose.vector() + eb);
    const Pose2 m = explorerFromBase(b, {t.rho + et(0), t.phi + et(1), t.theta + et(2)});
    samples.push_back(poseError(m, predicted.pose));
    mean += samples.back();
  }
  mean /= N;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& s : samples) cov += (s - mean) * (s - mean).transpose();
  cov /= (N - 1);
  for (int r = 0; r < 3; ++r) {
    INFO("diagonal " << r << ": Monte Carlo " << cov(r, r) << " vs first order "
                     << predicted.cov(r, r));
    CHECK(cov(r, r) == Approx(predicted.cov(r, r)).epsilon(0.05));
  }
  // Correlation between x and y (large here through the shared bearing).
  const double rho_mc = cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1));
  const double rho_fo = predicted.cov(0, 1) / std::sqrt(predicted.cov(0, 0) * predicted.cov(1, 1));
  CHECK(rho_mc == Approx(rho_fo).margin(0.05));
}
