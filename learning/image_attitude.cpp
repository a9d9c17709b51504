#include "learning/image_attitude.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace tether::learning {

namespace {

Eigen::Vector2d perp(const Eigen::Vector2d& p) { return {-p.y(), p.x()}; }

double medianOf(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

// Least squares of tilt and roll over the kept residuals; false if underdetermined.
bool solve(const std::vector<Eigen::Vector2d>& uv, const std::vector<Eigen::Vector2d>& e,
           const Eigen::Vector2d& centre, const std::vector<char>& keep, ImageAttitude* a) {
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  int n = 0;
  for (size_t j = 0; j < uv.size(); ++j) {
    if (!keep[j]) continue;
    Eigen::Matrix2d J;
    J.col(0) = Eigen::Vector2d(0.0, 1.0);
    J.col(1) = perp(uv[j] - centre);
    A += J.transpose() * J;
    b += J.transpose() * e[j];
    ++n;
  }
  Eigen::LDLT<Eigen::Matrix2d> ldlt(A);
  if (n < 3 || ldlt.info() != Eigen::Success || !(std::abs(ldlt.vectorD().minCoeff()) > 1e-9)) {
    return false;
  }
  const Eigen::Vector2d x = ldlt.solve(b);
  a->shift_px = Eigen::Vector2d(0.0, x(0));
  a->roll_rad = x(1);
  a->support = n;
  return true;
}

}  // namespace

Eigen::Vector2d ImageAttitude::motion(const Eigen::Vector2d& uv,
                                      const Eigen::Vector2d& centre) const {
  return shift_px + roll_rad * perp(uv - centre);
}

Eigen::Vector2d ImageAttitude::level(const Eigen::Vector2d& uv,
                                     const Eigen::Vector2d& centre) const {
  return uv - motion(uv, centre);
}

ImageAttitude fitImageAttitude(const std::vector<Eigen::Vector2d>& uv,
                               const std::vector<Eigen::Vector2d>& residual,
                               const Eigen::Vector2d& centre, int min_support) {
  const size_t n = std::min(uv.size(), residual.size());
  if (static_cast<int>(n) < min_support) return {};
  std::vector<char> keep(n, 1);
  ImageAttitude a;
  for (int round = 0; round < 3; ++round) {
    if (!solve(uv, residual, centre, keep, &a)) return {};
    std::vector<double> dev(n);
    for (size_t j = 0; j < n; ++j) dev[j] = (residual[j] - a.motion(uv[j], centre)).norm();
    const double limit = std::max(3.0 * 1.4826 * medianOf(dev), 2.0);
    int kept = 0;
    for (size_t j = 0; j < n; ++j) kept += keep[j] = dev[j] <= limit;
    if (kept < min_support) return {};
  }
  if (!solve(uv, residual, centre, keep, &a)) return {};
  return a;
}

}  // namespace tether::learning
