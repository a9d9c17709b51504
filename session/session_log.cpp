#include "session/session_log.h"

#include <algorithm>
#include <lcm/lcm-cpp.hpp>
#include <sstream>
#include <stdexcept>

#include "common/angle.h"
#include "common/channels.h"
#include "common/lcm_convert.h"
#include "common/lcm_log_check.h"
#include "common/lcm_log_reader.h"
#include "common/message_validation.h"
#include "common/relocation.h"
#include "tether/odometry_t.hpp"
#include "tether/truth_t.hpp"

namespace tether::session {

namespace {
// The event as a subscriber takes it: decoded and validated, or counted in `s.rejected`.
template <typename Msg>
bool take(const lcm::LogEvent* ev, const std::string& name, Msg& m, SessionLog& s) {
  const char* reason = nullptr;
  if (!common::decodeEvent(*ev, m)) {
    reason = "undecodable";
  } else if (common::validate(m)) {
    reason = "invalid";
  } else {
    return true;
  }
  ++s.rejected[reason][name];
  ++s.bad_events;
  return false;
}

// A base announcement from a station it stands at (not one it drives to).
void noteBaseStation(const tether::relocation_t& m, SessionLog& s) {
  try {
    const auto a = common::baseAnnouncementFromLcm(m);
    if (a && (a->state == common::BaseState::kTracking || a->state == common::BaseState::kLost))
      s.base_station = a->station;
  } catch (const std::invalid_argument&) {
    ++s.rejected["invalid"][common::channels::kRelocation];  // valid fields, no announcement
    ++s.bad_events;
  }
}
}  // namespace

SessionLog readSessionLog(const std::string& path, const std::string& prefix) {
  namespace ch = common::channels;
  common::LcmLogReader log(path);
  SessionLog s;
  while (const lcm::LogEvent* ev = log.next()) {
    ++s.events_by_channel[ev->channel];
    if (ev->channel.rfind(prefix, 0) != 0) continue;
    const std::string name = ev->channel.substr(prefix.size());
    if (name == ch::kTruth) {
      tether::truth_t m{};
      if (take(ev, name, m, s)) {
        for (int i = 0; i < m.num_robots; ++i) {
          const TimedPose tp{m.utime, common::fromLcm(m.poses[i])};
          if (m.names[i] == "explorer") s.truth_explorer.push_back(tp);
          if (m.names[i] == "base") s.truth_base.push_back(tp);
        }
      }
    } else if (name == ch::kExplorerOdom) {
      tether::odometry_t m{};
      if (take(ev, name, m, s)) s.odometry_explorer.push_back({m.utime, common::fromLcm(m.pose)});
    } else if (name == ch::kExplorerPose) {
      tether::pose_estimate_t m{};
      if (take(ev, name, m, s)) s.explorer_poses.push_back(m);
    } else if (name == ch::kCapture) {
      tether::capture_t m{};
      if (take(ev, name, m, s)) {
        m.image.data.clear();
        m.image.size = 0;
        s.captures.push_back(std::move(m));
      }
    } else if (name == ch::kTracker) {
      tether::tracker_t m{};
      if (take(ev, name, m, s)) s.tracker.push_back(m);
    } else if (name == ch::kPlan) {
      tether::plan_t m{};
      if (take(ev, name, m, s)) s.last_plan = std::move(m);
    } else if (name == ch::kRelocation) {
      tether::relocation_t m{};
      if (take(ev, name, m, s)) noteBaseStation(m, s);
    } else if (name == ch::kStatus) {
      tether::status_t m{};
      if (take(ev, name, m, s)) s.last_status[m.process] = m;
    }
  }
  auto byTime = [](const TimedPose& a, const TimedPose& b) { return a.utime < b.utime; };
  std::stable_sort(s.truth_explorer.begin(), s.truth_explorer.end(), byTime);
  std::stable_sort(s.truth_base.begin(), s.truth_base.end(), byTime);
  std::stable_sort(s.odometry_explorer.begin(), s.odometry_explorer.end(), byTime);
  return s;
}

std::string sensorProfileOf(const SessionLog& log) {
  const auto it = log.last_status.find("sim");
  if (it == log.last_status.end()) return "unknown";
  std::istringstream in(it->second.detail);
  std::string word, name;
  while (in >> word) {
    if (word == "profile" && in >> name) return name;
  }
  return "unknown";
}

common::Pose2 poseAt(const std::vector<TimedPose>& track, int64_t utime) {
  if (track.empty()) throw std::invalid_argument("poseAt: empty track");
  auto it = std::lower_bound(track.begin(), track.end(), utime,
                             [](const TimedPose& p, int64_t t) { return p.utime < t; });
  if (it == track.begin()) return track.front().pose;
  if (it == track.end()) return track.back().pose;
  const TimedPose& b = *it;
  const TimedPose& a = *(it - 1);
  const double f = b.utime == a.utime ? 0.0 : double(utime - a.utime) / double(b.utime - a.utime);
  return {a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
          a.pose.theta + f * common::angleDiff(b.pose.theta, a.pose.theta)};
}

}  // namespace tether::session
