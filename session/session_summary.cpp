#include "session/session_summary.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "common/angle.h"
#include "common/lcm_convert.h"
#include "common/status_message.h"

namespace tether::session {

void RunningErrorStats::add(double e) {
  ++n;
  mean += e;
  rms += e * e;
  last = e;
  max = std::max(max, e);
}

void RunningErrorStats::finish() {
  if (n == 0) return;
  mean /= n;
  rms = std::sqrt(rms / n);
}

nlohmann::json RunningErrorStats::json(double scale) const {
  return {{"n", n},
          {"mean", mean * scale},
          {"rms", rms * scale},
          {"max", max * scale},
          {"final", last * scale}};
}

double TrueTrack::distanceAt(int64_t t) const {
  auto it = std::lower_bound(distance_at.begin(), distance_at.end(), std::make_pair(t, -1.0));
  return it == distance_at.end() ? distance_m : it->second;
}

TrueTrack measureTrack(const SessionLog& log) {
  if (log.truth_explorer.size() < 2)
    throw std::runtime_error("the log has no TRUTH of the explorer");
  const auto& tr = log.truth_explorer;
  TrueTrack s;
  s.sim_s = (tr.back().utime - tr.front().utime) * 1e-6;
  bool turning = false;
  for (std::size_t i = 1; i < tr.size(); ++i) {
    const double dt = (tr[i].utime - tr[i - 1].utime) * 1e-6;
    const double d = std::hypot(tr[i].pose.x - tr[i - 1].pose.x, tr[i].pose.y - tr[i - 1].pose.y);
    const double dth = std::abs(common::angleDiff(tr[i].pose.theta, tr[i - 1].pose.theta));
    s.distance_m += d;
    s.rotation_rad += dth;
    s.distance_at.push_back({tr[i].utime, s.distance_m});
    if (dt <= 0) continue;
    const bool now = dth / dt > 0.1 && d / dt < 0.01;
    if (now && !turning) ++s.in_place_rotations;
    turning = now;
  }
  return s;
}

double positionError(const common::Pose2& e, const common::Pose2& truth) {
  return std::hypot(e.x - truth.x, e.y - truth.y);
}

double headingErrorDeg(const common::Pose2& e, const common::Pose2& truth) {
  return std::abs(common::rad2deg(common::angleDiff(e.theta, truth.theta)));
}

nlohmann::json processesJson(const SessionLog& log) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [process, st] : log.last_status) {
    nlohmann::json c = nlohmann::json::object();
    for (int i = 0; i < st.num_counters; ++i) c[st.counter_names[i]] = st.counter_values[i];
    j[process] = {{"state", st.state}, {"detail", st.detail}, {"counters", c}};
  }
  return j;
}

nlohmann::json rejectedJson(const SessionLog& log, const nlohmann::json& launcher) {
  nlohmann::json by = nlohmann::json::object();
  int64_t total = 0;
  auto add = [&](const std::string& process, const std::string& name, int64_t n) {
    const auto rc = common::parseRejectCounter(name);
    if (!rc || n <= 0) return;
    by[process][rc->first][rc->second] = n;
    total += n;
  };
  for (const auto& [process, st] : log.last_status) {
    for (int i = 0; i < st.num_counters; ++i)
      add(process, st.counter_names[i], st.counter_values[i]);
  }
  for (const auto& [name, n] : launcher.items())
    if (n.is_number_integer()) add("launcher", name, n.get<int64_t>());
  for (const auto& [reason, by_channel] : log.rejected) {
    for (const auto& [channel, n] : by_channel) {
      by["session_log"][reason][channel] = n;
      total += n;
    }
  }
  return {{"total", total}, {"by_process", by}};
}

namespace {
// Captures taken again: a (waypoint, heading) repeated, or (a resumed session plans with new
// waypoint ids) a capture at the place and heading of an earlier one.
int duplicatedCaptures(const std::vector<explorer_robot::CaptureRecord>& captures) {
  constexpr double kSamePlace = 0.03, kSameHeading = 0.17;  // m, rad
  std::set<std::pair<int, int>> taken;
  int duplicated = 0;
  for (size_t i = 0; i < captures.size(); ++i) {
    const auto& c = captures[i];
    bool again = !taken.insert({c.waypoint_id, c.heading_id}).second;
    for (size_t j = 0; j < i && !again; ++j) {
      const auto& o = captures[j];
      again = (o.fused.translation() - c.fused.translation()).norm() < kSamePlace &&
              std::abs(common::angleDiff(o.fused.theta, c.fused.theta)) < kSameHeading;
    }
    duplicated += again ? 1 : 0;
  }
  return duplicated;
}
}  // namespace

namespace {
// The capture slots (place and heading) of the explorer's last plan, and those of captures the
// plan does not hold: a resumed session's plan holds the waypoints planned since it resumed
// (new ids; a place taken in part before is planned again, its taken headings marked done, as
// the explorer does within half a spacing and 0.17 rad).
int plannedCaptures(const tether::plan_t& plan,
                    const std::vector<explorer_robot::CaptureRecord>& captures) {
  int planned = 0;
  std::set<int> ids;
  for (const auto& w : plan.waypoints) {
    planned += w.num_headings;
    ids.insert(w.id);
  }
  const double half = 0.5 * plan.spacing + 1e-9;
  auto inPlan = [&](const explorer_robot::CaptureRecord& c) {
    if (ids.count(c.waypoint_id)) return true;
    return std::any_of(plan.waypoints.begin(), plan.waypoints.end(), [&](const auto& w) {
      if (std::max(std::abs(w.x - c.fused.x), std::abs(w.y - c.fused.y)) > half) return false;
      return std::any_of(w.headings.begin(), w.headings.end(), [&](double h) {
        return std::abs(common::angleDiff(h, c.fused.theta)) <= 0.17;
      });
    });
  };
  for (const auto& c : captures) planned += inPlan(c) ? 0 : 1;
  return planned;
}
}  // namespace

SessionSummary summarize(const SessionLog& log,
                         const std::vector<explorer_robot::CaptureRecord>& captures) {
  const TrueTrack track = measureTrack(log);
  const auto& tr = log.truth_explorer;
  SessionSummary s;
  s.sim_s = track.sim_s;
  s.distance_m = track.distance_m;
  s.rotation_rad = track.rotation_rad;
  s.in_place_rotations = track.in_place_rotations;

  s.captures = static_cast<int>(captures.size());
  std::map<int64_t, int> logged;
  for (const auto& c : log.captures) ++logged[c.capture_id];
  for (const auto& [id, n] : logged) s.capture_events_duplicated += n - 1;
  for (const auto& c : captures) s.captures_logged += logged.count(c.capture_id) ? 1 : 0;
  s.captures_duplicated = duplicatedCaptures(captures);
  s.captures_planned = plannedCaptures(log.last_plan, captures);
  for (const auto& c : captures) {
    const common::Pose2 truth = poseAt(tr, c.utime);
    s.fused.add(positionError(c.fused, truth));
    s.odometry.add(positionError(c.odometry, truth));
    s.fused_heading_deg.add(headingErrorDeg(c.fused, truth));
    s.odometry_heading_deg.add(headingErrorDeg(c.odometry, truth));
  }
  for (RunningErrorStats* e :
       {&s.fused, &s.odometry, &s.fused_heading_deg, &s.odometry_heading_deg})
    e->finish();

  // Error against distance, sampled from the explorer's published estimates (about 2 Hz).
  int64_t last = 0;
  for (const auto& p : log.explorer_poses) {
    if (last != 0 && p.utime - last < 500000) continue;
    last = p.utime;
    const common::Pose2 truth = poseAt(tr, p.utime);
    const double dist = track.distanceAt(p.utime);
    s.odometry_error_by_distance.push_back(
        {dist, std::hypot(p.odometry_pose.x - truth.x, p.odometry_pose.y - truth.y)});
    s.fused_error_by_distance.push_back({dist, std::hypot(p.pose.x - truth.x, p.pose.y - truth.y)});
  }
  if (!log.explorer_poses.empty()) {
    s.fixes_used = log.explorer_poses.back().updates_accepted;
    s.fixes_rejected = log.explorer_poses.back().updates_rejected;
  }

  // Tracker messages; a base pose far from every earlier one is a new station (plans never
  // return to a station, and a stray message with an earlier station's pose is no relocation).
  std::vector<common::Pose2> stations;
  for (const auto& t : log.tracker) {
    ++s.tracker_messages;
    if (!t.valid) continue;
    ++s.tracker_valid;
    const common::Pose2 b = common::fromLcm(t.base_pose);
    const bool known = std::any_of(stations.begin(), stations.end(), [&](const common::Pose2& p) {
      return std::hypot(b.x - p.x, b.y - p.y) <= 0.05;
    });
    if (!known) {
      if (!stations.empty()) ++s.base_relocations;
      stations.push_back(b);
      s.base_sigma_by_station.push_back(std::sqrt(std::max(0.0, t.base_cov[0] + t.base_cov[4])));
    }
  }
  // The base counts its relocations itself; that count is authoritative (a re-estimated base
  // pose standing still is not one).
  const auto base = log.last_status.find("base");
  if (base != log.last_status.end()) {
    const auto& st = base->second;
    for (int i = 0; i < st.num_counters; ++i) {
      if (st.counter_names[i] == "relocations")
        s.base_relocations = static_cast<int>(st.counter_values[i]);
    }
  }
  return s;
}

nlohmann::json toJson(const SessionSummary& s) {
  nlohmann::json j;
  j["sim_s"] = s.sim_s;
  j["distance_m"] = s.distance_m;
  j["rotation_rad"] = s.rotation_rad;
  j["in_place_rotations"] = s.in_place_rotations;
  j["captures"] = s.captures;
  j["captures_in_log"] = s.captures_logged;
  j["captures_planned"] = s.captures_planned;
  j["captures_duplicated"] = s.captures_duplicated;
  j["capture_events_duplicated_in_log"] = s.capture_events_duplicated;
  j["tracker"] = {{"messages", s.tracker_messages},
                  {"valid", s.tracker_valid},
                  {"fixes_used", s.fixes_used},
                  {"fixes_rejected", s.fixes_rejected}};
  j["base"] = {{"relocations", s.base_relocations},
               {"sigma_m_by_station", s.base_sigma_by_station}};
  j["capture_error"] = {{"fused_cm", s.fused.json(100.0)},
                        {"odometry_cm", s.odometry.json(100.0)},
                        {"fused_heading_deg", s.fused_heading_deg.json(1.0)},
                        {"odometry_heading_deg", s.odometry_heading_deg.json(1.0)}};
  return j;
}

}  // namespace tether::session
