#include <catch2/catch.hpp>
#include <random>

#include "features/triangulation.h"

using namespace tether;

namespace {
landmarks::CameraInfo camera() { return landmarks::CameraInfo::fromHfov(320, 240, 1.047); }
}  // namespace

TEST_CASE("features seen from known poses triangulate within the expected error", "[features]") {
  const features::CameraMount mount{0.35, 0.0};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(1.0, 3.0), uz(0.0, 1.5), uy(-0.8, 0.8);
  std::normal_distribution<double> noise(0.0, 0.5);  // px
  // Five captures 10 cm apart along a line, looking +x at points 1-3 m away.
  std::vector<features::CameraPose> cams;
  for (int k = 0; k < 5; ++k)
    cams.push_back(features::cameraPose(common::Pose2(0.0, -0.2 + 0.1 * k, 0.0), mount));
  double worst_exact = 0.0, sum_sq = 0.0;
  int n = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d X(ux(rng), uy(rng), uz(rng));
    std::vector<features::Observation> exact, noisy;
    for (const auto& c : cams) {
      const auto uv = features::projectCamera(c.toCamera(X), camera());
      REQUIRE(uv);
      exact.push_back({c, *uv});
      noisy.push_back({c, *uv + Eigen::Vector2d(noise(rng), noise(rng))});
    }
    const auto t0 = features::triangulate(exact, camera());
    REQUIRE(t0.ok);
    worst_exact = std::max(worst_exact, (t0.position - X).norm());
    CHECK(t0.rms_px < 1e-6);
    const auto t1 = features::triangulate(noisy, camera());
    REQUIRE(t1.ok);
    // Depth error ~ depth^2 * sigma_px / (f * baseline): 3 m, 0.5 px, f 277 px, 0.4 m -> 4 cm.
    const double depth = X.x();
    const double expected = depth * depth * 0.5 / (camera().fx * 0.4);
    CHECK((t1.position - X).norm() < 4.0 * expected + 1e-3);
    sum_sq += (t1.position - X).squaredNorm() / (expected * expected);
    ++n;
    CHECK(t1.rms_px < 1.5);
  }
  CHECK(worst_exact < 1e-6);
  // On average the error is of the expected size, not far below (a test that could not fail).
  const double rms_ratio = std::sqrt(sum_sq / n);
  CHECK(rms_ratio > 0.1);
  CHECK(rms_ratio < 1.5);
}

TEST_CASE("triangulation reports an outlying view and the baseline angle", "[features]") {
  const features::CameraMount mount{0.0, 0.0};
  const Eigen::Vector3d X(2.0, 0.1, 0.3);
  std::vector<features::Observation> obs;
  for (int k = 0; k < 4; ++k) {
    const auto c = features::cameraPose(common::Pose2(0.0, 0.1 * k, 0.0), mount);
    obs.push_back({c, *features::projectCamera(c.toCamera(X), camera())});
  }
  // The widest pair: the rays from the two outer cameras, 0.3 m apart.
  const Eigen::Vector3d r0 = X.normalized(), r3 = (X - Eigen::Vector3d(0.0, 0.3, 0.0)).normalized();
  CHECK(features::triangulate(obs, camera()).max_angle_rad == Approx(std::acos(r0.dot(r3))));
  obs[2].uv += Eigen::Vector2d(12.0, 0.0);
  const auto t = features::triangulate(obs, camera());
  REQUIRE(t.ok);
  const auto worst = std::max_element(t.errors_px.begin(), t.errors_px.end());
  CHECK(worst - t.errors_px.begin() == 2);
  CHECK_FALSE(features::triangulate({obs[0]}, camera()).ok);
}
