#include "tracker/laser_scan.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/angle.h"

namespace tether::tracker {

LaserScan LaserScan::uniform(std::vector<float> ranges, double angle_min, double increment,
                             double range_min, double range_max) {
  if (!(increment > 0.0) || !std::isfinite(increment) || !std::isfinite(angle_min)) {
    throw std::invalid_argument("laser scan: angle_increment " + std::to_string(increment) +
                                " (expected a finite positive value)");
  }
  LaserScan s;
  s.angles.resize(ranges.size());
  for (size_t i = 0; i < ranges.size(); ++i) s.angles[i] = angle_min + increment * i;
  s.ranges = std::move(ranges);
  s.range_min = range_min;
  s.range_max = range_max;
  s.prepare();
  return s;
}

void LaserScan::prepare() {
  dirs.resize(angles.size());
  for (size_t i = 0; i < angles.size(); ++i) dirs[i] = {std::cos(angles[i]), std::sin(angles[i])};
}

Eigen::Vector2d LaserScan::pointSlow(int i) const {
  const double r = ranges[i];
  return {r * std::cos(angles[i]), r * std::sin(angles[i])};
}

bool LaserScan::fullCircle() const {
  if (angles.size() < 2) return false;
  const double inc = (angles.back() - angles.front()) / (angles.size() - 1);
  return angles.back() - angles.front() + 1.5 * inc >= 2.0 * common::kPi;
}

void LaserScan::check() const {
  if (angles.size() != ranges.size()) {
    throw std::invalid_argument("laser scan: " + std::to_string(ranges.size()) + " ranges but " +
                                std::to_string(angles.size()) + " angles");
  }
  for (size_t i = 0; i < angles.size(); ++i) {
    if (!std::isfinite(angles[i]) || (i > 0 && !(angles[i] > angles[i - 1]))) {
      throw std::invalid_argument("laser scan: beam angle " + std::to_string(i) + " = " +
                                  std::to_string(angles[i]) + " (expected finite, increasing)");
    }
  }
}

int LaserScan::lowerBound(double a) const {
  return static_cast<int>(std::lower_bound(angles.begin(), angles.end(), a) - angles.begin());
}

}  // namespace tether::tracker
