#pragma once
// The message type each tether channel carries (docs/DESIGN.md's table), and a message on a
// channel checked as its subscribers check it: decoded as that type (common/lcm_decode.h),
// then validated (common/message_validation.h). Plain bytes in, no LCM instance.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/channels.h"
#include "common/lcm_decode.h"
#include "common/message_validation.h"

namespace tether::relay {

// Every channel of common/channels.h, without a prefix.
const std::vector<std::string>& tetherChannels();

// Calls f with a default-constructed message of the type `channel` carries (f must return the
// same type for every message type). Throws std::invalid_argument for a channel not in
// tetherChannels().
template <typename F>
auto withChannelType(const std::string& channel, F&& f) {
  namespace ch = common::channels;
  if (channel == ch::kTruth) return f(tether::truth_t{});
  if (channel == ch::kBaseLaser) return f(tether::laser_scan_t{});
  if (channel == ch::kBaseCamera || channel == ch::kExplorerCamera) return f(tether::image_t{});
  if (channel == ch::kBaseOdom || channel == ch::kExplorerOdom) return f(tether::odometry_t{});
  if (channel == ch::kBaseCmd || channel == ch::kExplorerCmd) return f(tether::velocity_cmd_t{});
  if (channel == ch::kCameraRequest) return f(tether::camera_request_t{});
  if (channel == ch::kTracker) return f(tether::tracker_t{});
  if (channel == ch::kExplorerPose) return f(tether::pose_estimate_t{});
  if (channel == ch::kCapture) return f(tether::capture_t{});
  if (channel == ch::kPlan) return f(tether::plan_t{});
  if (channel == ch::kStatus) return f(tether::status_t{});
  if (channel == ch::kVisualFix) return f(tether::visual_fix_t{});
  if (channel == ch::kFloorMap) return f(tether::occupancy_grid_t{});
  if (channel == ch::kRelocation) return f(tether::relocation_t{});
  if (channel == ch::kProperty) return f(tether::property_reading_t{});
  throw std::invalid_argument("'" + channel + "' is not a tether channel (common/channels.h)");
}

// The LCM type name on `channel` ("laser_scan_t"); throws as withChannelType.
std::string messageTypeOf(const std::string& channel);

// What a subscriber of `channel` makes of these bytes.
enum class Reception { kAccepted, kUndecodable, kInvalid };
const char* receptionName(Reception r);
// `error` (if given) gets the validation's text for an invalid message.
Reception receiveOn(const std::string& channel, const uint8_t* data, size_t size,
                    std::string* error = nullptr);

}  // namespace tether::relay
