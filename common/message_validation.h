#pragma once
// Checks of incoming messages at the process boundary: finite numbers, consistent sizes.
// Each returns an error text, or nothing when the message is acceptable.

#include <optional>
#include <string>

#include "tether/camera_request_t.hpp"
#include "tether/image_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/status_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/velocity_cmd_t.hpp"
#include "tether/visual_fix_t.hpp"

namespace tether::common {

using ValidationResult = std::optional<std::string>;

ValidationResult validate(const tether::laser_scan_t& m);
ValidationResult validate(const tether::image_t& m);
ValidationResult validate(const tether::odometry_t& m);
ValidationResult validate(const tether::velocity_cmd_t& m);
ValidationResult validate(const tether::camera_request_t& m);
ValidationResult validate(const tether::tracker_t& m);
ValidationResult validate(const tether::pose_estimate_t& m);
ValidationResult validate(const tether::visual_fix_t& m);
// A process's heartbeat: a short name and state, bounded text, non-negative progress.
ValidationResult validate(const tether::status_t& m);

// A validator usable with LcmNode::subscribe.
template <typename Msg>
ValidationResult validateMessage(const Msg& m) {
  return validate(m);
}

}  // namespace tether::common
