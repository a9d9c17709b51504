// The input path of every message type a tether process receives: decoding (common/
// lcm_decode.h, as LcmNode and the log readers do) and then the checks the receiving process
// applies before acting on it (common/message_validation.h, the relocation handshake, the
// floor grid, image decoding, the laser scan the base's tracker is given, of either laser type).
// The input is one encoded message of any type, as it would arrive on a channel: each type's
// decoder is tried, and only the one whose fingerprint matches gets past its first eight bytes.
// Expected errors: a message that does not decode or validate, std::invalid_argument from the
// converters that document it, common::ImageCodecError.
#include <stdexcept>

#include "common/image_codec.h"
#include "common/laser_scan_lcm.h"
#include "common/lcm_decode.h"
#include "common/message_validation.h"
#include "common/occupancy_grid_lcm.h"
#include "common/relocation.h"
#include "tests/fuzz/fuzz_input.h"
#include "tether/capture_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/range_bearing_t.hpp"
#include "tether/truth_t.hpp"
#include "tracker/laser_scan.h"

namespace {

using namespace tether;

template <typename Msg, typename Check>
void receive(const uint8_t* data, size_t size, Check check) {
  Msg m;
  if (!common::decodeMessage(data, size, m)) return;
  check(m);
}

template <typename Msg>
void receiveValidated(const uint8_t* data, size_t size) {
  receive<Msg>(data, size, [](const Msg& m) { common::validate(m); });
}

// tether-base, tether-explorer, tether-localize: the image itself once the message passed.
void image(const image_t& m) {
  if (common::validate(m)) return;
  try {
    common::decodeImage(m);
  } catch (const common::ImageCodecError&) {
  }
}

// tether-base: the scan its laser tracker is given.
void laserScan(const common::LaserScanMetres& m) {
  try {
    tracker::LaserScan::uniform(m.ranges, m.angle_min, m.angle_increment, m.range_min, m.range_max);
  } catch (const std::invalid_argument&) {
  }
}
void laserScan(const laser_scan_t& m) {
  if (!common::validate(m)) laserScan(common::scanInMetres(m));
}
// The float scan of older logs, as tether-base --log reads it.
void oldLaserScan(const laser_scan_f32_t& m) {
  if (!common::validate(m)) laserScan(common::scanInMetres(m));
}

// tether-base reads the explorer's requests, tether-explorer the base's announcements.
void relocation(const relocation_t& m) {
  try {
    common::explorerRequestFromLcm(m);
  } catch (const std::invalid_argument&) {
  }
  try {
    common::baseAnnouncementFromLcm(m);
  } catch (const std::invalid_argument&) {
  }
}

void floorMap(const occupancy_grid_t& m) {
  try {
    common::stationGridFromLcm(m);
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  receive<laser_scan_t>(data, size, [](const laser_scan_t& m) { laserScan(m); });
  receive<laser_scan_f32_t>(data, size, oldLaserScan);
  receive<image_t>(data, size, image);
  receive<relocation_t>(data, size, relocation);
  receive<occupancy_grid_t>(data, size, floorMap);
  receive<capture_t>(data, size, [](const capture_t& m) { image(m.image); });
  receiveValidated<odometry_t>(data, size);
  receiveValidated<velocity_cmd_t>(data, size);
  receiveValidated<camera_request_t>(data, size);
  receiveValidated<tracker_t>(data, size);
  receiveValidated<pose_estimate_t>(data, size);
  receiveValidated<visual_fix_t>(data, size);
  receiveValidated<status_t>(data, size);
  // Received by the viewer and evaluation only, which read them without further checks.
  receive<truth_t>(data, size, [](const truth_t&) {});
  receive<plan_t>(data, size, [](const plan_t&) {});
  receive<range_bearing_t>(data, size, [](const range_bearing_t&) {});
  return 0;
}
