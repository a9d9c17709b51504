#include "session/session_summary.h"

#include <cmath>
#include <stdexcept>

#include "common/angle.h"
#include "common/lcm_convert.h"

namespace tether::session {

void ErrorStats::add(double e) {
  ++n;
  mean += e;
  rms += e * e;
  max = std::max(max, e);
}

void ErrorStats::finish() {
  if (n == 0) return;
  mean /= n;
  rms = std::sqrt(rms / n);
}

SessionSummary summarize(const SessionLog& log,
                         const std::vector<explorer_robot::CaptureRecord>& captures) {
  if (log.truth_explorer.size() < 2) throw std::runtime_error("the log has no TRUTH of the explorer");
  SessionSummary s;
  const auto& tr = log.truth_explorer;
  s.sim_s = (tr.back().utime - tr.front().utime) * 1e-6;

  // Distance, rotation and in-place turning episodes from the true track.
  std::vector<std::pair<int64_t, double>> distance_at;  // utime -> distance so far
  bool turning = false;
  for (std::size_t i = 1; i < tr.size(); ++i) {
    const double dt = (tr[i].utime - tr[i - 1].utime) * 1e-6;
    const double d = std::hypot(tr[i].pose.x - tr[i - 1].pose.x, tr[i].pose.y - tr[i - 1].pose.y);
    const double dth = std::abs(common::angleDiff(tr[i].pose.theta, tr[i - 1].pose.theta));
    s.distance_m += d;
    s.rotation_rad += dth;
    distance_at.push_back({tr[i].utime, s.distance_m});
    if (dt <= 0) continue;
    const bool now = dth / dt > 0.1 && d / dt < 0.01;
    if (now && !turning) ++s.in_place_rotations;
    turning = now;
  }
  auto distanceAt = [&](int64_t t) {
    auto it = std::lower_bound(distance_at.begin(), distance_at.end(), std::make_pair(t, -1.0));
    return it == distance_at.end() ? s.distance_m : it->second;
  };

  s.captures = static_cast<int>(captures.size());
  s.captures_logged = static_cast<int>(log.captures.size());
  for (const auto& c : captures) {
    const common::Pose2 truth = poseAt(tr, c.utime);
    const common::Pose2& fused = c.fused;
    const common::Pose2& odo = c.odometry;
    s.fused.add(std::hypot(fused.x - truth.x, fused.y - truth.y));
    s.odometry.add(std::hypot(odo.x - truth.x, odo.y - truth.y));
    s.fused_heading_deg.add(std::abs(common::rad2deg(common::angleDiff(fused.theta, truth.theta))));
    s.odometry_heading_deg.add(std::abs(common::rad2deg(common::angleDiff(odo.theta, truth.theta))));
  }
  for (ErrorStats* e : {&s.fused, &s.odometry, &s.fused_heading_deg, &s.odometry_heading_deg}) e->finish();

  // Error against distance, sampled from the explorer's published estimates (about 2 Hz).
  int64_t last = 0;
  for (const auto& p : log.explorer_poses) {
    if (last != 0 && p.utime - last < 500000) continue;
    last = p.utime;
    const common::Pose2 truth = poseAt(tr, p.utime);
    const double dist = distanceAt(p.utime);
    s.odometry_error_by_distance.push_back(
        {dist, std::hypot(p.odometry_pose.x - truth.x, p.odometry_pose.y - truth.y)});
    s.fused_error_by_distance.push_back({dist, std::hypot(p.pose.x - truth.x, p.pose.y - truth.y)});
  }
  if (!log.explorer_poses.empty()) {
    s.fixes_used = log.explorer_poses.back().updates_accepted;
    s.fixes_rejected = log.explorer_poses.back().updates_rejected;
  }

  // Tracker messages; a change of the base pose the tracker used is a relocation.
  bool have_station = false;
  common::Pose2 station;
  for (const auto& t : log.tracker) {
    ++s.tracker_messages;
    if (!t.valid) continue;
    ++s.tracker_valid;
    const common::Pose2 b = common::fromLcm(t.base_pose);
    if (!have_station || std::hypot(b.x - station.x, b.y - station.y) > 0.05) {
      if (have_station) ++s.base_relocations;
      have_station = true;
      station = b;
      s.base_sigma_by_station.push_back(std::sqrt(std::max(0.0, t.base_cov[0] + t.base_cov[4])));
    }
  }
  return s;
}

nlohmann::json toJson(const SessionSummary& s) {
  auto stats = [](const ErrorStats& e, double scale) {
    return nlohmann::json{{"n", e.n}, {"mean", e.mean * scale}, {"rms", e.rms * scale}, {"max", e.max * scale}};
  };
  nlohmann::json j;
  j["sim_s"] = s.sim_s;
  j["distance_m"] = s.distance_m;
  j["rotation_rad"] = s.rotation_rad;
  j["in_place_rotations"] = s.in_place_rotations;
  j["captures"] = s.captures;
  j["captures_in_log"] = s.captures_logged;
  j["tracker"] = {{"messages", s.tracker_messages}, {"valid", s.tracker_valid},
                  {"fixes_used", s.fixes_used}, {"fixes_rejected", s.fixes_rejected}};
  j["base"] = {{"relocations", s.base_relocations}, {"sigma_m_by_station", s.base_sigma_by_station}};
  j["capture_error"] = {{"fused_cm", stats(s.fused, 100.0)},
                        {"odometry_cm", stats(s.odometry, 100.0)},
                        {"fused_heading_deg", stats(s.fused_heading_deg, 1.0)},
                        {"odometry_heading_deg", stats(s.odometry_heading_deg, 1.0)}};
  return j;
}

}  // namespace tether::session
