#pragma once
// BASE_LASER's ranges between metres and the message's millimetres (lcmtypes/laser_scan_t.lcm),
// and the scan of either message type, the current one or the float one of older logs
// (laser_scan_f32_t), as one plain struct in metres.

#include <cstdint>
#include <vector>

#include "tether/laser_scan_f32_t.hpp"
#include "tether/laser_scan_t.hpp"

namespace tether::common {

// The largest range a laser_scan_t carries: 65535 mm.
constexpr double kMaxLaserRange = 65.535;

// One range in m from its stored millimetres (the bits of a uint16_t), 0 for no return.
inline float rangeFromMillimetres(int16_t stored) {
  return static_cast<float>(static_cast<uint16_t>(stored)) * 0.001f;
}
// One range in m to stored millimetres, rounded to the nearest. 0 (no return) and anything not
// positive stay 0; a positive range below half a millimetre becomes 1 mm, so that it is not taken
// for no return; ranges beyond kMaxLaserRange become 65535 mm.
int16_t rangeToMillimetres(float range_m);

// A scan as the trackers read it: limits and ranges in m.
struct LaserScanMetres {
  int64_t utime = 0;
  float angle_min = 0, angle_increment = 0, range_min = 0, range_max = 0;
  std::vector<float> ranges;  // m; 0 for no return
};

LaserScanMetres scanInMetres(const tether::laser_scan_t& m);
LaserScanMetres scanInMetres(const tether::laser_scan_f32_t& m);  // no rounding
tether::laser_scan_t laserScanMessage(const LaserScanMetres& s);
// An older log's scan as today's message (ranges rounded to millimetres).
tether::laser_scan_t upgradeLaserScan(const tether::laser_scan_f32_t& m);

}  // namespace tether::common
