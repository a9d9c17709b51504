#pragma once
// The explorer's mapping mission as a state machine driven by message time: legs (each with a
// base station), waypoints, capture headings. At each waypoint the robot stops, waits for a
// tracker fix taken after it stopped, turns to each capture heading and asks for an image.
// When tracker fixes stop arriving it stops and waits; if they stay away it backs up towards
// the last pose at which it was tracked, and turns on the spot if that does not help (some
// headings show the laser a single fin). Between legs it parks and waits for the base to report
// that it tracks from the next station. Waypoints may be appended as legs are planned: with
// none left it stands still, waiting for more, until finish() says there are none. Knows
// nothing of LCM: the process feeds it inputs and carries out its outputs.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "common/pose2.h"
#include "common/waypoint_controller.h"

namespace tether::explorer_robot {

using common::ControllerParams;
using common::VelocityCommand;
using common::WaypointController;

struct MissionWaypoint {
  int id = 0;
  int leg = 0;
  double x = 0.0, y = 0.0;       // m, world
  std::vector<double> headings;  // rad, world; captured in this order; empty: a via-point
  bool goal = false;  // a via-point to reach even with no capture after it (a transfer point)
};

struct MissionParams {
  double settle_s = 0.4;           // s standing still before a fix or image counts as "stopped"
  double fix_timeout_s = 2.0;      // s without a fix while moving: stop and wait
  double lost_wait_s = 6.0;        // s waiting for the tracker before backing up
  double backup_step_m = 0.3;      // m, how far back towards the last tracked pose
  double search_turn = 0.8;        // rad, turn on the spot when backing up did not help
  double capture_timeout_s = 3.0;  // s waiting for an image before asking again (no limit: a
                                   // camera that never answers shows as a stalled session)
};

struct MissionInputs {
  int64_t utime = 0;                             // us, message time
  common::Pose2 pose;                            // fused estimate
  std::optional<int64_t> last_fix_utime;         // time of the newest accepted tracker fix
  std::optional<common::Pose2> last_fixed_pose;  // fused pose right after that fix
  int base_station = -1;       // station the base reports tracking from (-1: unknown)
  bool base_tracking = false;  // base says it is tracking (not relocating)
};

struct MissionOutputs {
  VelocityCommand cmd;
  bool request_capture = false;  // ask the camera for an image now
  int waypoint_id = -1, heading_id = -1, leg = -1;
  std::optional<int> wants_base_at;  // leg whose station the base must move to
};

class Mission {
 public:
  enum class State {
    kWaitingForFix,
    kWaitingForBase,
    kWaitingForPlan,
    kDriving,
    kSettling,
    kTurning,
    kSettlingForCapture,
    kCapturing,
    kLost,
    kBackingUp,
    kSearchTurn,
    kDone
  };

  Mission(std::vector<MissionWaypoint> waypoints, MissionParams params = {},
          ControllerParams controller = {});

  // Marks captures already taken (resume after a restart): they are skipped.
  void markDone(int waypoint_id, int heading_id);

  MissionOutputs step(const MissionInputs& in);
  // More waypoints (ids continuing the existing ones), e.g. the next leg.
  void append(const std::vector<MissionWaypoint>& waypoints, int64_t utime);
  // No more waypoints will come: once those given are done, the mission is done.
  void finish(int64_t utime);
  // The image for the pending capture arrived and was stored.
  void captureStored();

  State state() const { return state_; }
  static const char* stateName(State s);
  bool done() const { return state_ == State::kDone; }
  bool waitingForPlan() const { return state_ == State::kWaitingForPlan; }
  const std::vector<MissionWaypoint>& waypoints() const { return wps_; }
  int waypointsDone() const { return waypoints_done_; }
  int waypointCount() const { return static_cast<int>(wps_.size()); }
  int capturesPending() const;
  int currentLeg() const;
  int lostEvents() const { return lost_events_; }
  int captureRetries() const { return capture_retries_; }
  // Images taken, and waypoints left, with no fix since the robot stopped there.
  int unfixedCaptures() const { return unfixed_captures_; }
  int unfixedStops() const { return unfixed_stops_; }

 private:
  void advanceToNextWork(const MissionInputs& in);
  bool hasWorkAfter(std::size_t index) const;
  bool fixFresh(const MissionInputs& in, double max_age_s) const;
  bool fixSince(const MissionInputs& in, int64_t since) const;
  // One per state of step() with more than a few lines; each may change state and fill `out`.
  void stepDriving(const MissionInputs& in, MissionOutputs& out);
  void stepSettling(const MissionInputs& in, MissionOutputs& out);
  void stepSettlingForCapture(const MissionInputs& in, MissionOutputs& out);
  void stepLost(const MissionInputs& in);
  void stepBackingUp(const MissionInputs& in, MissionOutputs& out);
  void stepSearchTurn(const MissionInputs& in, MissionOutputs& out);
  void enter(State s, int64_t utime);

  std::vector<MissionWaypoint> wps_;
  MissionParams p_;
  WaypointController ctrl_;
  std::set<std::pair<int, int>> done_;
  State state_ = State::kWaitingForFix;
  State resume_state_ = State::kDriving;
  int64_t state_since_ = 0;
  std::size_t wp_ = 0;       // current waypoint index
  std::size_t heading_ = 0;  // current heading index at that waypoint
  int active_leg_ = -1;      // leg whose station the base has confirmed
  bool finished_ = false;    // no waypoints will be appended
  int waypoints_done_ = 0;
  bool via_reached_ = false;  // the current via-point has been reached
  int capture_retries_ = 0;
  int unfixed_captures_ = 0;
  int unfixed_stops_ = 0;
  double turn_target_ = 0.0;
  int backups_in_a_row_ = 0;  // a blocked back-up must not repeat for ever
  int lost_events_ = 0;
  common::Pose2 backup_target_;
};

}  // namespace tether::explorer_robot
