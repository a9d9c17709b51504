#include "common/message_validation.h"

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <vector>

#include "common/laser_scan_lcm.h"
#include "common/occupancy_grid_lcm.h"
#include "common/relocation.h"

namespace tether::common {

namespace {
bool plausible(double v) { return std::isfinite(v) && std::abs(v) <= kMaxMagnitude; }
bool plausible(std::initializer_list<double> values) {
  for (double v : values) {
    if (!plausible(v)) return false;
  }
  return true;
}
bool plausibleArray(const double* a, int n) {
  for (int i = 0; i < n; ++i) {
    if (!plausible(a[i])) return false;
  }
  return true;
}
bool plausibleVector(const std::vector<double>& a) {
  return plausibleArray(a.data(), static_cast<int>(a.size()));
}
bool plausiblePose(const tether::pose2_t& p) { return plausible({p.x, p.y, p.theta}); }
bool plausibleCov(const double* c) { return plausibleArray(c, 9); }

ValidationResult badTime(const char* what, int64_t utime) {
  if (utime >= 0 && utime <= kMaxUtime) return std::nullopt;
  return std::string(what) + ": time " + std::to_string(utime) + " us";
}

// Names and states are identifiers; anything longer than this is not one.
constexpr size_t kMaxName = 64;
constexpr int kMaxStations = 10000;

// The fields both laser types share.
template <typename Scan>
ValidationResult badScanLimits(const Scan& m, size_t ranges) {
  if (auto e = badTime("laser scan", m.utime)) return e;
  if (m.num_ranges <= 0 || m.num_ranges != static_cast<int32_t>(ranges)) {
    return "laser scan: num_ranges " + std::to_string(m.num_ranges) + " but " +
           std::to_string(ranges) + " ranges";
  }
  if (!plausible({m.angle_min, m.angle_increment, m.range_max, m.range_min}) ||
      m.angle_increment == 0.0f || m.range_max <= 0.0f) {
    return std::string("laser scan: bad angle or range limits");
  }
  return std::nullopt;
}
}  // namespace

ValidationResult validate(const tether::laser_scan_t& m) {
  if (auto e = badScanLimits(m, m.ranges_mm.size())) return e;
  // Every stored range is a millimetre count; a limit beyond the largest one is no scan of this
  // type (compared as a float: 65.535 is no float).
  if (m.range_max > static_cast<float>(kMaxLaserRange))
    return "laser scan: range_max " + std::to_string(m.range_max) + " m beyond 65.535";
  return std::nullopt;
}

ValidationResult validate(const tether::laser_scan_f32_t& m) {
  if (auto e = badScanLimits(m, m.ranges.size())) return e;
  for (float r : m.ranges) {
    if (!plausible(r) || r < 0.0f) return "laser scan: range " + std::to_string(r);
  }
  return std::nullopt;
}

ValidationResult validate(const tether::image_t& m) {
  if (auto e = badTime("image", m.utime)) return e;
  if (m.width <= 0 || m.height <= 0 || m.width > 16384 || m.height > 16384) {
    return "image: size " + std::to_string(m.width) + "x" + std::to_string(m.height);
  }
  if (m.size != static_cast<int32_t>(m.data.size()))
    return std::string("image: size field disagrees with data");
  if (m.encoding < tether::image_t::GRAY8 || m.encoding > tether::image_t::JPEG)
    return "image: unknown encoding " + std::to_string(m.encoding);
  if (!plausible({m.pan, m.fx, m.fy, m.cx, m.cy}))
    return std::string("image: non-finite or absurd pan or intrinsics");
  return std::nullopt;
}

ValidationResult validate(const tether::odometry_t& m) {
  if (auto e = badTime("odometry", m.utime)) return e;
  if (!plausiblePose(m.pose) || !plausible({m.d_left, m.d_right, m.v, m.omega, m.distance})) {
    return std::string("odometry: non-finite or absurd value");
  }
  return std::nullopt;
}

ValidationResult validate(const tether::velocity_cmd_t& m) {
  if (auto e = badTime("velocity command", m.utime)) return e;
  if (!plausible({m.v, m.omega})) return std::string("velocity command: non-finite value");
  return std::nullopt;
}

ValidationResult validate(const tether::camera_request_t& m) {
  if (auto e = badTime("camera request", m.utime)) return e;
  if (!plausible({m.pan})) return std::string("camera request: non-finite pan");
  if (m.camera != "base" && m.camera != "explorer") {
    return "camera request: camera name of " + std::to_string(m.camera.size()) + " characters";
  }
  if (m.action < tether::camera_request_t::CAPTURE ||
      m.action > tether::camera_request_t::PAN_AND_CAPTURE) {
    return "camera request: unknown action " + std::to_string(m.action);
  }
  return std::nullopt;
}

ValidationResult validate(const tether::tracker_t& m) {
  if (auto e = badTime("tracker", m.utime)) return e;
  if (m.reason.size() > kMaxName) {
    return "tracker: reason of " + std::to_string(m.reason.size()) + " characters";
  }
  if (m.num_used != static_cast<int32_t>(m.used_beams.size()))
    return std::string("tracker: num_used disagrees");
  // Without a target the poses are undefined (NaN, tracker_t.lcm): nobody reads them.
  if (!m.valid) return std::nullopt;
  if (!plausiblePose(m.base_pose) || !plausibleCov(m.base_cov))
    return std::string("tracker: non-finite or absurd base pose");
  if (!plausible({m.rho, m.phi, m.theta, m.quality}) || !plausibleCov(m.cov_rpt) ||
      !plausiblePose(m.explorer_pose) || !plausibleCov(m.explorer_cov)) {
    return std::string("tracker: non-finite or absurd value");
  }
  return std::nullopt;
}

ValidationResult validate(const tether::pose_estimate_t& m) {
  if (auto e = badTime("pose estimate", m.utime)) return e;
  if (!plausiblePose(m.pose) || !plausibleCov(m.cov) || !plausiblePose(m.odometry_pose)) {
    return std::string("pose estimate: non-finite or absurd value");
  }
  if (m.updates_accepted < 0 || m.updates_rejected < 0)
    return std::string("pose estimate: negative update counts");
  return std::nullopt;
}

ValidationResult validate(const tether::property_reading_t& m) {
  if (auto e = badTime("property reading", m.utime)) return e;
  if (m.name.empty() || m.name.size() > kMaxName || m.units.size() > kMaxName) {
    return "property reading: name of " + std::to_string(m.name.size()) + " and units of " +
           std::to_string(m.units.size()) + " characters";
  }
  if (!plausible({m.value, m.sigma}) || m.sigma < 0) {
    return std::string("property reading: non-finite or absurd value, or negative sigma");
  }
  return std::nullopt;
}

ValidationResult validate(const tether::visual_fix_t& m) {
  if (auto e = badTime("visual fix", m.utime)) return e;
  if (!plausiblePose(m.pose) || !plausibleCov(m.cov) || std::isnan(m.log_likelihood))
    return std::string("visual fix: non-finite or absurd value");
  return std::nullopt;
}

ValidationResult validate(const tether::status_t& m) {
  if (auto e = badTime("status", m.utime)) return e;
  // Bounds far above what any process sends, so that a forged heartbeat cannot put megabytes
  // into a summary or a progress line. Counter names carry a channel (rejectCounters).
  constexpr size_t kMaxDetail = 4096, kMaxCounterName = 128;
  constexpr int kMaxCounters = 1024;
  if (m.process.empty() || m.process.size() > kMaxName) {
    return "status: process name of " + std::to_string(m.process.size()) + " characters";
  }
  if (m.state.size() > kMaxName || m.detail.size() > kMaxDetail) {
    return "status: state or detail longer than " + std::to_string(kMaxDetail) + " characters";
  }
  if (m.done < 0 || m.total < 0) {
    return "status: progress " + std::to_string(m.done) + " of " + std::to_string(m.total);
  }
  if (m.num_counters < 0 || m.num_counters > kMaxCounters ||
      m.counter_names.size() != static_cast<size_t>(m.num_counters) ||
      m.counter_values.size() != static_cast<size_t>(m.num_counters)) {
    return "status: " + std::to_string(m.num_counters) + " counters";
  }
  for (const std::string& name : m.counter_names) {
    if (name.size() > kMaxCounterName)
      return "status: counter name longer than " + std::to_string(kMaxCounterName) + " characters";
  }
  return std::nullopt;
}

ValidationResult validate(const tether::truth_t& m) {
  if (auto e = badTime("truth", m.utime)) return e;
  if (m.num_robots < 0 || m.num_robots > 64 ||
      m.names.size() != static_cast<size_t>(m.num_robots) ||
      m.poses.size() != static_cast<size_t>(m.num_robots)) {
    return "truth: " + std::to_string(m.num_robots) + " robots";
  }
  for (int i = 0; i < m.num_robots; ++i) {
    if (m.names[i].size() > kMaxName || !plausiblePose(m.poses[i]))
      return "truth: robot " + std::to_string(i) + " has a bad name or pose";
  }
  return std::nullopt;
}

ValidationResult validate(const tether::capture_t& m) {
  if (auto e = badTime("capture", m.utime)) return e;
  if (m.capture_id < 0) return "capture: id " + std::to_string(m.capture_id);
  if (auto e = validate(m.image)) return "capture: " + *e;
  if (!plausiblePose(m.fused_pose) || !plausibleCov(m.fused_cov) ||
      !plausiblePose(m.odometry_pose) || !plausiblePose(m.tracker_pose) ||
      !plausibleCov(m.tracker_cov)) {
    return std::string("capture: non-finite or absurd pose");
  }
  return std::nullopt;
}

ValidationResult validate(const tether::plan_t& m) {
  if (auto e = badTime("plan", m.utime)) return e;
  if (m.world.size() > 256) return "plan: world name of " + std::to_string(m.world.size());
  if (!plausible(m.spacing) || m.spacing < 0.0) return std::string("plan: spacing");
  if (m.num_legs < 0 || m.num_legs > kMaxStations ||
      m.base_stations.size() != static_cast<size_t>(m.num_legs) || m.num_waypoints < 0 ||
      m.waypoints.size() != static_cast<size_t>(m.num_waypoints) || m.waypoints_done < 0 ||
      m.waypoints_done > m.num_waypoints) {
    return "plan: " + std::to_string(m.num_legs) + " legs, " + std::to_string(m.num_waypoints) +
           " waypoints, " + std::to_string(m.waypoints_done) + " done";
  }
  for (const auto& p : m.base_stations) {
    if (!plausiblePose(p)) return std::string("plan: non-finite or absurd base station");
  }
  for (const auto& w : m.waypoints) {
    if (!plausible({w.x, w.y}) || w.num_headings < 0 || w.num_headings > 64 ||
        w.headings.size() != static_cast<size_t>(w.num_headings) || !plausibleVector(w.headings))
      return "plan: waypoint " + std::to_string(w.id);
  }
  return std::nullopt;
}

ValidationResult validate(const tether::occupancy_grid_t& m) {
  if (auto e = badTime("occupancy grid", m.utime)) return e;
  if (!plausible({m.resolution, m.origin_x, m.origin_y}) || !plausiblePose(m.station_pose) ||
      m.station > kMaxStations || m.version < 0) {
    return std::string("occupancy grid: absurd station, version, resolution or origin");
  }
  return stationGridError(m);
}

ValidationResult validate(const tether::relocation_t& m) {
  if (auto e = badTime("relocation", m.utime)) return e;
  if (!plausiblePose(m.station_pose) || !plausiblePose(m.next_pose) || !plausibleVector(m.area_x) ||
      !plausibleVector(m.area_y) || !plausibleVector(m.next_area_x) ||
      !plausibleVector(m.next_area_y) || m.station > kMaxStations ||
      m.next_station > kMaxStations) {
    return std::string("relocation: absurd station, pose or area");
  }
  auto sized = [](int32_t n, const std::vector<double>& x, const std::vector<double>& y) {
    return n >= 0 && x.size() == static_cast<size_t>(n) && y.size() == static_cast<size_t>(n);
  };
  if (!sized(m.num_area, m.area_x, m.area_y) ||
      !sized(m.num_next_area, m.next_area_x, m.next_area_y))
    return std::string("relocation: area counts disagree");
  try {
    if (m.sender == tether::relocation_t::BASE) {
      baseAnnouncementFromLcm(m);
    } else if (m.sender == tether::relocation_t::EXPLORER) {
      explorerRequestFromLcm(m);
    } else {
      return "relocation: unknown sender " + std::to_string(m.sender);
    }
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

}  // namespace tether::common
