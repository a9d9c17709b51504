#include "logtool/message_fingerprints.h"

#include <cstdio>
#include <unordered_map>

#include "tether/camera_request_t.hpp"
#include "tether/capture_t.hpp"
#include "tether/image_t.hpp"
#include "tether/laser_scan_f32_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/occupancy_grid_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/pose2_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/range_bearing_t.hpp"
#include "tether/relocation_t.hpp"
#include "tether/status_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/truth_t.hpp"
#include "tether/velocity_cmd_t.hpp"
#include "tether/visual_fix_t.hpp"
#include "tether/waypoint_t.hpp"

namespace tether::logtool {

namespace {

template <typename... Msg>
std::unordered_map<int64_t, std::string> tableOf() {
  std::unordered_map<int64_t, std::string> t;
  (t.emplace(Msg::getHash(), Msg::getTypeName()), ...);
  return t;
}

const std::unordered_map<int64_t, std::string>& table() {
  static const auto t = tableOf<camera_request_t, capture_t, image_t, laser_scan_f32_t,
                                laser_scan_t, occupancy_grid_t, odometry_t, plan_t, pose2_t,
                                pose_estimate_t, range_bearing_t, relocation_t, status_t, tracker_t,
                                truth_t, velocity_cmd_t, visual_fix_t, waypoint_t>();
  return t;
}

}  // namespace

std::optional<int64_t> fingerprintOf(const uint8_t* data, int64_t size) {
  if (!data || size < 8) return std::nullopt;
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | data[i];
  return static_cast<int64_t>(v);
}

std::string typeNameOf(int64_t fingerprint) {
  const auto it = table().find(fingerprint);
  return it == table().end() ? std::string() : it->second;
}

std::string describeType(const uint8_t* data, int64_t size) {
  const auto f = fingerprintOf(data, size);
  if (!f) return "short";
  std::string name = typeNameOf(*f);
  if (!name.empty()) return name;
  char hex[40];
  std::snprintf(hex, sizeof hex, "unknown 0x%016llx",
                static_cast<unsigned long long>(static_cast<uint64_t>(*f)));
  return hex;
}

}  // namespace tether::logtool
