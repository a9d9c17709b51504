#include "sim/floor_rocking.h"

#include <cmath>
#include <random>

#include "common/angle.h"

namespace tether::sim {

FloorSurface::FloorSurface(const FloorRocking& p) {
  if (p.floor_tilt == 0.0) return;
  std::mt19937_64 rng(static_cast<uint64_t>(p.seed) * 0x9E3779B97F4A7C15ull + 17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr int kWaves = 8;
  double sum_k2 = 0.0;
  for (int i = 0; i < kWaves; ++i) {
    const double dir = 2.0 * common::kPi * u(rng);
    const double lambda = p.wavelength_m * (0.7 + 0.7 * u(rng));
    const double k = 2.0 * common::kPi / lambda;
    waves_.push_back(
        {Eigen::Vector2d(k * std::cos(dir), k * std::sin(dir)), 2.0 * common::kPi * u(rng)});
    sum_k2 += k * k;
  }
  // Along a unit direction e the slope is sum A (k.e) cos(.): its variance over the floor is
  // A^2 sum (k.e)^2 / 2, on average over directions A^2 sum |k|^2 / 4.
  amplitude_ = std::tan(p.floor_tilt) / std::sqrt(sum_k2 / 4.0);
}

double FloorSurface::height(double x, double y) const {
  double h = 0.0;
  for (const Wave& w : waves_) h += std::sin(w.k.x() * x + w.k.y() * y + w.phase);
  return amplitude_ * h;
}

Eigen::Vector2d FloorSurface::slope(double x, double y) const {
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (const Wave& w : waves_) g += w.k * std::cos(w.k.x() * x + w.k.y() * y + w.phase);
  return amplitude_ * g;
}

Eigen::Vector3d FloorSurface::normal(double x, double y) const {
  const Eigen::Vector2d g = slope(x, y);
  return Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
}

}  // namespace tether::sim
