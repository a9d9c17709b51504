// Suite `geometry`: cost of the SE(2) and eq. 1.1 primitives.
#include <chrono>
#include <random>

#include "bench/suite_registry.h"
#include "common/pose2.h"
#include "common/tracker_relation.h"

namespace tether::bench {
namespace {

template <typename F>
double nsPerCall(int n, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) f(i);
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
         n;
}

nlohmann::json runGeometry(const BenchOptions& opt) {
  using namespace tether::common;
  const int n = opt.quick ? 200000 : 5000000;
  std::mt19937 rng(opt.seed);
  std::uniform_real_distribution<double> u(-5, 5);
  std::vector<Pose2> poses(1024);
  for (auto& p : poses) p = Pose2(u(rng), u(rng), u(rng));
  PoseWithCovariance base{poses[0], Eigen::Matrix3d::Identity() * 1e-4};
  const Eigen::Matrix3d tcov = Eigen::Matrix3d::Identity() * 1e-5;
  volatile double sink = 0.0;

  nlohmann::json out;
  out["calls"] = n;
  out["ns_per_compose"] =
      nsPerCall(n, [&](int i) { sink = sink + poses[i & 1023].compose(poses[(i + 1) & 1023]).x; });
  out["ns_per_compose_with_jacobians"] = nsPerCall(n, [&](int i) {
    Eigen::Matrix3d Ja, Jb;
    sink = sink + poses[i & 1023].compose(poses[(i + 1) & 1023], &Ja, &Jb).x + Ja(0, 2);
  });
  out["ns_per_eq11"] = nsPerCall(n, [&](int i) {
    sink = sink + explorerFromBase(poses[i & 1023], {3.0 + (i & 7), 0.1 * (i & 15), 0.2}).x;
  });
  out["ns_per_eq11_with_covariance"] = nsPerCall(n, [&](int i) {
    base.pose = poses[i & 1023];
    sink = sink + explorerFromBase(base, {3.0 + (i & 7), 0.1 * (i & 15), 0.2}, tcov).cov(0, 0);
  });
  return out;
}

const bool registered =
    registerSuite("geometry", "ns per SE(2) compose and per eq. 1.1 with covariance", runGeometry);

}  // namespace
}  // namespace tether::bench
