#pragma once
// Checks of incoming messages at the process boundary: a plausible time, finite numbers of a
// plausible magnitude, consistent sizes, bounded text. Each returns an error text, or nothing
// when the message is acceptable. A hostile host can publish any bytes on any channel
// (relay/README.md, tether-flood): what passes here is what processes act on.

#include <cstdint>
#include <optional>
#include <string>

#include "tether/camera_request_t.hpp"
#include "tether/capture_t.hpp"
#include "tether/image_t.hpp"
#include "tether/laser_scan_f32_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/occupancy_grid_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/property_reading_t.hpp"
#include "tether/relocation_t.hpp"
#include "tether/status_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/truth_t.hpp"
#include "tether/velocity_cmd_t.hpp"
#include "tether/visual_fix_t.hpp"

namespace tether::common {

using ValidationResult = std::optional<std::string>;

// Message times are microseconds after an epoch (simulation time, or a driver's clock; 0 where
// a sender has none yet, as a default-made message): never negative, and beyond 2^53 us (the year
// 2255 of the Unix epoch) a time is no longer exact in the doubles the processes compute with.
constexpr int64_t kMaxUtime = int64_t{1} << 53;
// No measurement, pose or covariance of the system comes near a billion (m, rad, px, m/s, m²).
constexpr double kMaxMagnitude = 1e9;

ValidationResult validate(const tether::laser_scan_t& m);
// The laser scan of older logs (read, never published).
ValidationResult validate(const tether::laser_scan_f32_t& m);
ValidationResult validate(const tether::image_t& m);
ValidationResult validate(const tether::odometry_t& m);
ValidationResult validate(const tether::velocity_cmd_t& m);
ValidationResult validate(const tether::camera_request_t& m);
ValidationResult validate(const tether::tracker_t& m);
ValidationResult validate(const tether::pose_estimate_t& m);
ValidationResult validate(const tether::visual_fix_t& m);
// A property sensor's reading: a short name, finite value, non-negative sigma.
ValidationResult validate(const tether::property_reading_t& m);
// A process's heartbeat: a short name and state, bounded text, non-negative progress.
ValidationResult validate(const tether::status_t& m);
ValidationResult validate(const tether::truth_t& m);
ValidationResult validate(const tether::capture_t& m);
ValidationResult validate(const tether::plan_t& m);
// The grid's sizes and cells as occupancy_grid_lcm.h reads them.
ValidationResult validate(const tether::occupancy_grid_t& m);
// Either side of the handshake, as relocation.h reads it.
ValidationResult validate(const tether::relocation_t& m);

// A validator usable with LcmNode::subscribe.
template <typename Msg>
ValidationResult validateMessage(const Msg& m) {
  return validate(m);
}

}  // namespace tether::common
