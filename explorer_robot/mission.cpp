#include "explorer_robot/mission.h"

#include <cmath>

#include "common/angle.h"

namespace tether::explorer_robot {

namespace {
double seconds(int64_t dt_us) { return static_cast<double>(dt_us) * 1e-6; }
}  // namespace

Mission::Mission(std::vector<MissionWaypoint> waypoints, MissionParams params,
                 ControllerParams controller)
    : wps_(std::move(waypoints)), p_(params), ctrl_(controller), finished_(!wps_.empty()) {}

void Mission::append(const std::vector<MissionWaypoint>& waypoints, int64_t utime) {
  wps_.insert(wps_.end(), waypoints.begin(), waypoints.end());
  if (state_ == State::kWaitingForPlan) {
    MissionInputs in;
    in.utime = utime;
    advanceToNextWork(in);
  }
}

void Mission::finish(int64_t utime) {
  finished_ = true;
  if (state_ == State::kWaitingForPlan && wp_ >= wps_.size()) enter(State::kDone, utime);
}

void Mission::markDone(int waypoint_id, int heading_id) { done_.insert({waypoint_id, heading_id}); }

const char* Mission::stateName(State s) {
  switch (s) {
    case State::kWaitingForFix:
      return "waiting_for_fix";
    case State::kWaitingForBase:
      return "waiting_for_base";
    case State::kWaitingForPlan:
      return "waiting_for_plan";
    case State::kDriving:
      return "driving";
    case State::kSettling:
      return "settling";
    case State::kTurning:
      return "turning";
    case State::kSettlingForCapture:
      return "settling_for_capture";
    case State::kCapturing:
      return "capturing";
    case State::kLost:
      return "lost";
    case State::kBackingUp:
      return "backing_up";
    case State::kSearchTurn:
      return "search_turn";
    case State::kDone:
      return "done";
  }
  return "unknown";
}

int Mission::capturesPending() const {
  int n = 0;
  for (const auto& w : wps_)
    for (std::size_t h = 0; h < w.headings.size(); ++h)
      if (!done_.count({w.id, static_cast<int>(h)})) ++n;
  return n;
}

int Mission::currentLeg() const { return wp_ < wps_.size() ? wps_[wp_].leg : -1; }

void Mission::enter(State s, int64_t utime) {
  state_ = s;
  state_since_ = utime;
}

bool Mission::fixFresh(const MissionInputs& in, double max_age_s) const {
  return in.last_fix_utime && seconds(in.utime - *in.last_fix_utime) <= max_age_s;
}

bool Mission::fixSince(const MissionInputs& in, int64_t since) const {
  return in.last_fix_utime && *in.last_fix_utime >= since;
}

bool Mission::hasWorkAfter(std::size_t index) const {
  for (std::size_t i = index + 1; i < wps_.size(); ++i) {
    if (wps_[i].goal) return true;
    for (std::size_t h = 0; h < wps_[i].headings.size(); ++h)
      if (!done_.count({wps_[i].id, static_cast<int>(h)})) return true;
  }
  return false;
}

// Skips waypoints whose captures are all done and moves to the next piece of work.
void Mission::advanceToNextWork(const MissionInputs& in) {
  while (wp_ < wps_.size()) {
    const auto& w = wps_[wp_];
    if (w.headings.empty()) {
      // A via-point (around an obstacle) matters only if work remains beyond it.
      if (!via_reached_ && (w.goal || hasWorkAfter(wp_))) break;
    } else {
      while (heading_ < w.headings.size() && done_.count({w.id, static_cast<int>(heading_)}))
        ++heading_;
      if (heading_ < w.headings.size()) break;
    }
    via_reached_ = false;
    ++waypoints_done_;
    ++wp_;
    heading_ = 0;
  }
  if (wp_ >= wps_.size()) {
    enter(finished_ ? State::kDone : State::kWaitingForPlan, in.utime);
    return;
  }
  if (wps_[wp_].leg != active_leg_) {
    enter(State::kWaitingForBase, in.utime);
    return;
  }
  enter(State::kDriving, in.utime);
}

void Mission::stepDriving(const MissionInputs& in, MissionOutputs& out) {
  if (!fixFresh(in, p_.fix_timeout_s)) {
    ++lost_events_;
    resume_state_ = State::kDriving;
    enter(State::kLost, in.utime);
    return;
  }
  bool arrived = false;
  out.cmd = ctrl_.driveTo(in.pose, wps_[wp_].x, wps_[wp_].y, &arrived);
  if (arrived && wps_[wp_].headings.empty()) {
    via_reached_ = true;
    advanceToNextWork(in);
  } else if (arrived) {
    enter(State::kSettling, in.utime);
  }
}

void Mission::stepSettling(const MissionInputs& in, MissionOutputs& out) {
  // Stopped: wait for a fix taken after the robot came to rest, then correct the position.
  if (seconds(in.utime - state_since_) >= p_.settle_s &&
      fixSince(in, state_since_ + static_cast<int64_t>(p_.settle_s * 1e6))) {
    bool arrived = false;
    out.cmd = ctrl_.driveTo(in.pose, wps_[wp_].x, wps_[wp_].y, &arrived);
    if (arrived) {
      enter(State::kTurning, in.utime);
    } else {
      enter(State::kDriving, in.utime);
    }
  } else if (seconds(in.utime - state_since_) > p_.settle_s + p_.lost_wait_s) {
    // Arrived on fresh fixes but none since stopping (at this heading the target may show
    // the tracker a single fin): turn to the first capture heading, which may show two.
    ++unfixed_stops_;
    enter(State::kTurning, in.utime);
  }
}

void Mission::stepSettlingForCapture(const MissionInputs& in, MissionOutputs& out) {
  if (seconds(in.utime - state_since_) >= p_.settle_s &&
      fixSince(in, state_since_ + static_cast<int64_t>(p_.settle_s * 1e6))) {
    // The fix may have moved the estimate: check the heading once more before the image.
    bool arrived = false;
    ctrl_.turnTo(in.pose, wps_[wp_].headings[heading_], &arrived);
    if (!arrived) {
      enter(State::kTurning, in.utime);
      return;
    }
    out.request_capture = true;
    enter(State::kCapturing, in.utime);
  } else if (seconds(in.utime - state_since_) > p_.settle_s + p_.lost_wait_s) {
    // Standing where the last fix was taken, only turned on the spot since: take the image
    // at the filter's pose (its covariance says how good) rather than wait for ever.
    ++unfixed_captures_;
    out.request_capture = true;
    enter(State::kCapturing, in.utime);
  }
}

void Mission::stepLost(const MissionInputs& in) {
  if (fixFresh(in, p_.fix_timeout_s)) {
    enter(resume_state_, in.utime);
  } else if (seconds(in.utime - state_since_) > p_.lost_wait_s && in.last_fixed_pose) {
    // Back up part of the way towards where the tracker last saw us; once there, turn on
    // the spot: another heading shows the tracker other fins.
    const common::Pose2 last = *in.last_fixed_pose;
    const double dx = last.x - in.pose.x, dy = last.y - in.pose.y;
    const double d = std::hypot(dx, dy);
    if (d < 2 * ctrl_.params().position_tol || backups_in_a_row_ >= 2) {
      backups_in_a_row_ = 0;
      turn_target_ = in.pose.theta + p_.search_turn;
      enter(State::kSearchTurn, in.utime);
      return;
    }
    const double f = d > p_.backup_step_m ? p_.backup_step_m / d : 1.0;
    backup_target_ = {in.pose.x + f * dx, in.pose.y + f * dy, in.pose.theta};
    ++backups_in_a_row_;
    enter(State::kBackingUp, in.utime);
  }
}

void Mission::stepBackingUp(const MissionInputs& in, MissionOutputs& out) {
  if (fixFresh(in, p_.fix_timeout_s)) {
    enter(resume_state_, in.utime);
    return;
  }
  // Reverse rather than turn around: the last tracked pose is usually behind us.
  bool arrived = false;
  const common::Pose2 flipped{in.pose.x, in.pose.y, in.pose.theta + common::kPi};
  VelocityCommand c = ctrl_.driveTo(flipped, backup_target_.x, backup_target_.y, &arrived);
  out.cmd = {-c.v, c.omega};
  // Arrived, or blocked (something behind us): wait again, then turn on the spot.
  if (arrived || seconds(in.utime - state_since_) > p_.lost_wait_s) enter(State::kLost, in.utime);
}

void Mission::stepSearchTurn(const MissionInputs& in, MissionOutputs& out) {
  if (fixFresh(in, p_.fix_timeout_s)) {
    enter(resume_state_, in.utime);
    return;
  }
  bool arrived = false;
  out.cmd = ctrl_.turnTo(in.pose, turn_target_, &arrived);
  if (arrived) enter(State::kLost, in.utime);
}

MissionOutputs Mission::step(const MissionInputs& in) {
  MissionOutputs out;
  if (wp_ < wps_.size()) {
    out.waypoint_id = wps_[wp_].id;
    out.heading_id = static_cast<int>(heading_);
    out.leg = wps_[wp_].leg;
  }
  bool arrived = false;
  switch (state_) {
    case State::kWaitingForFix:
      if (in.last_fix_utime) {
        // The base tracks from the first leg's station at the start.
        if (active_leg_ < 0 && !wps_.empty()) active_leg_ = wps_.front().leg;
        advanceToNextWork(in);
      }
      break;

    case State::kWaitingForBase:
      out.wants_base_at = wps_[wp_].leg;
      if (in.base_tracking && in.base_station == wps_[wp_].leg && fixSince(in, state_since_)) {
        active_leg_ = wps_[wp_].leg;
        enter(State::kDriving, in.utime);
      }
      break;

    case State::kDriving:
      stepDriving(in, out);
      break;
    case State::kSettling:
      stepSettling(in, out);
      break;

    case State::kTurning:
      out.cmd = ctrl_.turnTo(in.pose, wps_[wp_].headings[heading_], &arrived);
      if (arrived) enter(State::kSettlingForCapture, in.utime);
      break;

    case State::kSettlingForCapture:
      stepSettlingForCapture(in, out);
      break;

    case State::kCapturing:
      if (seconds(in.utime - state_since_) > p_.capture_timeout_s) {
        ++capture_retries_;
        out.request_capture = true;
        state_since_ = in.utime;
      }
      break;

    case State::kLost:
      stepLost(in);
      break;
    case State::kBackingUp:
      stepBackingUp(in, out);
      break;
    case State::kSearchTurn:
      stepSearchTurn(in, out);
      break;

    case State::kWaitingForPlan:
    case State::kDone:
      break;
  }
  return out;
}

void Mission::captureStored() {
  if (state_ != State::kCapturing) return;
  done_.insert({wps_[wp_].id, static_cast<int>(heading_)});
  ++heading_;
  MissionInputs in;
  in.utime = state_since_;
  const int leg_before = active_leg_;
  advanceToNextWork(in);
  active_leg_ = leg_before;
}

}  // namespace tether::explorer_robot
