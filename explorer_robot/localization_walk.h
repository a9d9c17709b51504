#pragma once
// The explorer's single-robot mission (paper §1.6.2.1: "vision-based estimate combined with an
// odometry prior"): no base, no tracker. A pose EKF starts at a known pose and predicts with
// odometry; the robot drives a route of goals on that estimate. At the end of each step it
// turns to the nearest viewing direction of the map, settles, asks for one image and waits for
// the visual fix stamped with that image's time; the fix is fused when the localizer accepted
// it and it passes the EKF's Mahalanobis gate. Optionally (max_views > 1), when the localizer
// rejects the view (a blank or too near wall, a part the map lacks), the robot turns to another
// viewing direction and looks again (the paper: "an observation from a different viewing
// direction would return an estimate with higher confidence"). Every stop ends in one record (fused
// pose, odometry-only pose, what became of its last fix). Knows nothing of LCM: the process feeds
// it messages and carries out its outputs, driven by message time.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "common/tracker_relation.h"
#include "common/waypoint_controller.h"
#include "fusion/pose_ekf.h"
#include "fusion/visual_fix_noise.h"

namespace tether::explorer_robot {

struct LocalizationWalkParams {
  double settle_s = 0.4;           // s standing still before the image
  double capture_timeout_s = 3.0;  // s without the image: ask again ...
  int capture_attempts = 3;        // ... this many requests in all, then go on without a fix
  double fix_timeout_s = 10.0;     // s of message time from the image to its fix (the localizer
                                   // runs in wall time: a fast simulation needs a long timeout)
  double step_timeout_s = 60.0;    // s driving and turning one step before giving it up
  // Views at one stop: after a view the localizer rejects, the robot turns to the untried
  // viewing direction of the map nearest the one it looked in (or the view chooser's pick among
  // the untried) and looks again, up to this many. 1 (one view per stop) is the default: on the
  // lab with the exp2 map (12 seeds, 20 steps) 4 used 200 of 240 fixes against 126 but the fused
  // stop error was worse (2.6 against 1.6 cm mean; more turning, and fixes 30-60 cm off where
  // the tracker's shadow left the map empty).
  int max_views = 1;
  fusion::VisualFixNoise fix_noise;
  // The filter; its odometry buffer must reach back past fix_timeout_s (a fix is applied at
  // its image's time). With one fix per stop, two gated fixes in a row mean the estimate is
  // lost (a wrong fix got in), not the fixes: its covariance is then inflated so that the next
  // one can pull it back (lab, seed 6: five correct fixes gated in a row after one 28 cm off).
  fusion::PoseEkfParams ekf = [] {
    fusion::PoseEkfParams e;
    e.buffer_horizon_s = 30.0;
    e.lost_after_rejections = 2;
    return e;
  }();
};

// What became of a stop's visual fix.
enum class FixOutcome {
  kUsed,                 // fused
  kGated,                // the localizer accepted it; the EKF's gate refused it
  kRejectedByLocalizer,  // accepted = false (likelihood under the threshold)
  kTimedOut,             // no fix for the image within fix_timeout_s
  kNoImage,              // no image after capture_attempts requests
  kInvalid,              // the EKF could not use it (degenerate covariance, too old)
};
const char* fixOutcomeName(FixOutcome o);

struct WalkStopRecord {
  int step = 0;               // 1-based
  int64_t utime = 0;          // us, time of the fused and odometry poses below
  int64_t image_utime = -1;   // us, -1: no image
  common::Pose2 goal;         // the step's goal (its heading: the move's direction)
  bool reached = true;        // false: the step timed out (blocked)
  double view_heading = 0.0;  // rad, world: where the camera looked (the last view)
  int views = 0;              // viewing directions looked in at this stop
  common::Pose2 fused;        // EKF, after this stop's fix
  Eigen::Matrix3d fused_cov = Eigen::Matrix3d::Zero();
  common::Pose2 odometry;                         // odometry alone from the same start
  std::optional<common::PoseWithCovariance> fix;  // as received (before the noise floor)
  bool fix_accepted = false;                      // the localizer's flag
  double mahalanobis2 = -1.0;                     // of the fix's innovation; -1: not computed
  FixOutcome outcome = FixOutcome::kNoImage;
};

struct WalkCounters {
  int64_t fixes_used = 0;
  int64_t fixes_gated = 0;
  int64_t fixes_rejected_by_localizer = 0;  // per view
  int64_t extra_views = 0;                  // turns to another direction after a rejected view
  int64_t fixes_timed_out = 0;
  int64_t fixes_invalid = 0;
  int64_t fixes_unmatched = 0;  // a fix for no image awaited (late, or someone else's)
  int64_t stops_without_image = 0;
  int64_t image_retries = 0;
  int64_t images_unmatched = 0;  // an image answering no pending request
  int64_t steps_blocked = 0;
};

struct WalkOutputs {
  common::VelocityCommand cmd;
  std::optional<int64_t> request_image;  // ask the camera for an image with this request id
  std::optional<WalkStopRecord> stop;    // a stop has just been completed
};

// Chooses where the camera looks at a stop: from the robot's estimate, the directions the map
// knows and the step's own heading, a world heading (rad).
using ViewChooser = std::function<double(
    const common::Pose2& estimate, const std::vector<double>& view_headings, double goal_heading)>;
// The default: the view heading nearest the goal's (the goal's own when there are none).
double nearestViewHeading(const std::vector<double>& view_headings, double goal_heading);

class LocalizationWalk {
 public:
  enum class State {
    kWaitingForOdometry,
    kDriving,
    kTurning,
    kSettling,
    kCapturing,
    kWaitingForFix,
    kDone
  };

  // `goals`: the route (each a pose; its heading chooses the view). `view_headings` (rad,
  // world): the directions the map knows; the robot turns to the one nearest a goal's heading
  // before the image (empty: it looks along the goal's heading). `start`: the filter's initial
  // pose and covariance. Throws std::invalid_argument on bad parameters.
  LocalizationWalk(std::vector<common::Pose2> goals, std::vector<double> view_headings,
                   const common::PoseWithCovariance& start, LocalizationWalkParams params = {},
                   common::ControllerParams controller = {});

  // Replaces the default view choice (nearestViewHeading), e.g. by the direction in which the
  // map has the most landmarks from the current estimate.
  void setViewChooser(ViewChooser chooser) { choose_view_ = std::move(chooser); }

  // An odometry pose (any odometry frame). The first one starts the filter at the start pose.
  // Returns false if the filter refused it (not newer than the previous one).
  bool addOdometry(int64_t utime, const common::Pose2& odom_pose);
  // An image arrived answering `request_id`, taken at `image_utime`. Returns false (counted)
  // unless it answers the pending request of this stop.
  bool imageArrived(int64_t request_id, int64_t image_utime);
  // A visual fix for the image taken at `utime`. Returns false (counted) unless it is the fix
  // this stop waits for.
  bool visualFix(int64_t utime, const common::PoseWithCovariance& fix, bool accepted);
  // Advances the mission to message time `utime`.
  WalkOutputs step(int64_t utime);

  State state() const { return state_; }
  static const char* stateName(State s);
  // Every stop made and its record handed out by step().
  bool done() const { return state_ == State::kDone && !finished_; }
  int stepsDone() const { return static_cast<int>(step_); }
  int stepCount() const { return static_cast<int>(goals_.size()); }
  const WalkCounters& counters() const { return counters_; }
  const fusion::PoseEkf& ekf() const { return ekf_; }
  // The estimate the robot drives on (the start pose until odometry arrives).
  common::Pose2 pose() const { return ekf_.initialized() ? ekf_.pose() : start_.pose; }
  // Where the camera looks at the current stop (rad, world): the heading the robot turns to,
  // and faces from kSettling to kWaitingForFix, when its image is asked for.
  double viewHeading() const { return current_.view_heading; }

 private:
  void enter(State s, int64_t utime);
  void finishStop(FixOutcome outcome);
  // After a rejected view: turns to another direction if one is left; false when none is.
  bool lookAgain();
  double seconds(int64_t since) const;

  std::vector<common::Pose2> goals_;
  std::vector<double> view_headings_;
  ViewChooser choose_view_;
  common::PoseWithCovariance start_;
  LocalizationWalkParams p_;
  common::WaypointController ctrl_;
  fusion::PoseEkf ekf_;
  State state_ = State::kWaitingForOdometry;
  int64_t now_ = 0;
  int64_t state_since_ = 0;
  int64_t step_since_ = 0;
  std::size_t step_ = 0;  // index of the current step = steps completed
  WalkStopRecord current_;
  int attempts_ = 0;
  int64_t next_request_ = 1;
  int64_t first_request_of_stop_ = 0;  // of the current view
  std::vector<double> looked_;         // view headings of this stop so far
  std::optional<WalkStopRecord> finished_;
  WalkCounters counters_;
};

// The per-stop CSV: header, and one line (no newline) per record.
std::string walkStopCsvHeader();
std::string walkStopCsvLine(const WalkStopRecord& r);

}  // namespace tether::explorer_robot
