#include "common/message_validation.h"

#include <cmath>

namespace tether::common {

namespace {
bool finite(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}
bool finiteArray(const double* a, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(a[i])) return false;
  }
  return true;
}
bool finitePose(const tether::pose2_t& p) { return finite({p.x, p.y, p.theta}); }
}  // namespace

ValidationResult validate(const tether::laser_scan_t& m) {
  if (m.num_ranges <= 0 || m.num_ranges != static_cast<int32_t>(m.ranges.size())) {
    return "laser scan: num_ranges " + std::to_string(m.num_ranges) + " but " +
           std::to_string(m.ranges.size()) + " ranges";
  }
  if (!finite({m.angle_min, m.angle_increment, m.range_max, m.range_min}) ||
      m.angle_increment == 0.0f || m.range_max <= 0.0f) {
    return std::string("laser scan: bad angle or range limits");
  }
  for (float r : m.ranges) {
    if (!std::isfinite(r) || r < 0.0f) return "laser scan: range " + std::to_string(r);
  }
  return std::nullopt;
}

ValidationResult validate(const tether::image_t& m) {
  if (m.width <= 0 || m.height <= 0 || m.width > 16384 || m.height > 16384) {
    return "image: size " + std::to_string(m.width) + "x" + std::to_string(m.height);
  }
  if (m.size != static_cast<int32_t>(m.data.size()))
    return std::string("image: size field disagrees with data");
  if (!finite({m.pan, m.fx, m.fy, m.cx, m.cy}))
    return std::string("image: non-finite pan or intrinsics");
  return std::nullopt;
}

ValidationResult validate(const tether::odometry_t& m) {
  if (!finitePose(m.pose) || !finite({m.d_left, m.d_right, m.v, m.omega, m.distance})) {
    return std::string("odometry: non-finite value");
  }
  return std::nullopt;
}

ValidationResult validate(const tether::velocity_cmd_t& m) {
  if (!finite({m.v, m.omega})) return std::string("velocity command: non-finite value");
  return std::nullopt;
}

ValidationResult validate(const tether::camera_request_t& m) {
  if (!finite({m.pan})) return std::string("camera request: non-finite pan");
  if (m.action < tether::camera_request_t::CAPTURE ||
      m.action > tether::camera_request_t::PAN_AND_CAPTURE) {
    return "camera request: unknown action " + std::to_string(m.action);
  }
  return std::nullopt;
}

ValidationResult validate(const tether::tracker_t& m) {
  if (!m.valid) return std::nullopt;
  if (!finite({m.rho, m.phi, m.theta, m.quality}) || !finiteArray(m.cov_rpt, 9) ||
      !finitePose(m.base_pose) || !finitePose(m.explorer_pose) || !finiteArray(m.base_cov, 9) ||
      !finiteArray(m.explorer_cov, 9)) {
    return std::string("tracker: non-finite value");
  }
  if (m.num_used != static_cast<int32_t>(m.used_beams.size()))
    return std::string("tracker: num_used disagrees");
  return std::nullopt;
}

ValidationResult validate(const tether::pose_estimate_t& m) {
  if (!finitePose(m.pose) || !finiteArray(m.cov, 9) || !finitePose(m.odometry_pose)) {
    return std::string("pose estimate: non-finite value");
  }
  return std::nullopt;
}

ValidationResult validate(const tether::visual_fix_t& m) {
  if (!finitePose(m.pose) || !finiteArray(m.cov, 9))
    return std::string("visual fix: non-finite value");
  return std::nullopt;
}

ValidationResult validate(const tether::status_t& m) {
  // Bounds far above what any process sends, so that a forged heartbeat cannot put megabytes
  // into a summary or a progress line.
  constexpr size_t kMaxName = 64, kMaxDetail = 4096;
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
    if (name.size() > kMaxName) return "status: counter name longer than 64 characters";
  }
  return std::nullopt;
}

}  // namespace tether::common
