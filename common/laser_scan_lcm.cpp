#include "common/laser_scan_lcm.h"

#include <algorithm>
#include <cmath>

namespace tether::common {

int16_t rangeToMillimetres(float range_m) {
  if (!(range_m > 0.0f)) return 0;  // no return, and NaN
  const double mm = std::round(static_cast<double>(range_m) * 1000.0);
  const auto u = static_cast<uint16_t>(std::min(std::max(mm, 1.0), 65535.0));
  return static_cast<int16_t>(u);
}

LaserScanMetres scanInMetres(const tether::laser_scan_t& m) {
  LaserScanMetres s{m.utime, m.angle_min, m.angle_increment, m.range_min, m.range_max, {}};
  s.ranges.reserve(m.ranges_mm.size());
  for (int16_t r : m.ranges_mm) s.ranges.push_back(rangeFromMillimetres(r));
  return s;
}

LaserScanMetres scanInMetres(const tether::laser_scan_f32_t& m) {
  return {m.utime, m.angle_min, m.angle_increment, m.range_min, m.range_max, m.ranges};
}

tether::laser_scan_t laserScanMessage(const LaserScanMetres& s) {
  tether::laser_scan_t m{};
  m.utime = s.utime;
  m.angle_min = s.angle_min;
  m.angle_increment = s.angle_increment;
  m.range_min = s.range_min;
  m.range_max = s.range_max;
  m.ranges_mm.reserve(s.ranges.size());
  for (float r : s.ranges) m.ranges_mm.push_back(rangeToMillimetres(r));
  m.num_ranges = static_cast<int32_t>(m.ranges_mm.size());
  return m;
}

tether::laser_scan_t upgradeLaserScan(const tether::laser_scan_f32_t& m) {
  return laserScanMessage(scanInMetres(m));
}

}  // namespace tether::common
