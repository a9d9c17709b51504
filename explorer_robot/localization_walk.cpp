#include "explorer_robot/localization_walk.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/angle.h"

namespace tether::explorer_robot {

double nearestViewHeading(const std::vector<double>& view_headings, double goal_heading) {
  double view = goal_heading, best = std::numeric_limits<double>::infinity();
  for (double h : view_headings) {
    const double d = std::abs(common::angleDiff(h, goal_heading));
    if (d < best) {
      best = d;
      view = h;
    }
  }
  return view;
}

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("LocalizationWalk: " + what);
}
}  // namespace

const char* fixOutcomeName(FixOutcome o) {
  switch (o) {
    case FixOutcome::kUsed:
      return "used";
    case FixOutcome::kGated:
      return "gated";
    case FixOutcome::kRejectedByLocalizer:
      return "rejected_by_localizer";
    case FixOutcome::kTimedOut:
      return "timed_out";
    case FixOutcome::kNoImage:
      return "no_image";
    case FixOutcome::kInvalid:
      return "invalid";
  }
  return "unknown";
}

const char* LocalizationWalk::stateName(State s) {
  switch (s) {
    case State::kWaitingForOdometry:
      return "waiting_for_odometry";
    case State::kDriving:
      return "driving";
    case State::kTurning:
      return "turning";
    case State::kSettling:
      return "settling";
    case State::kCapturing:
      return "capturing";
    case State::kWaitingForFix:
      return "waiting_for_fix";
    case State::kDone:
      return "done";
  }
  return "unknown";
}

LocalizationWalk::LocalizationWalk(std::vector<common::Pose2> goals,
                                   std::vector<double> view_headings,
                                   const common::PoseWithCovariance& start,
                                   LocalizationWalkParams params,
                                   common::ControllerParams controller)
    : goals_(std::move(goals)),
      view_headings_(std::move(view_headings)),
      start_(start),
      p_(params),
      ctrl_(controller),
      ekf_(params.ekf) {
  require(p_.settle_s >= 0.0, "settle_s must be >= 0, got " + std::to_string(p_.settle_s));
  require(p_.capture_timeout_s > 0.0, "capture_timeout_s must be > 0");
  require(p_.capture_attempts >= 1, "capture_attempts must be >= 1");
  require(p_.step_timeout_s > 0.0, "step_timeout_s must be > 0");
  require(p_.max_views >= 1, "max_views must be >= 1, got " + std::to_string(p_.max_views));
  // A fix older than the filter's odometry buffer could not be applied at its own time.
  require(p_.fix_timeout_s > 0.0 && p_.fix_timeout_s < p_.ekf.buffer_horizon_s,
          "fix_timeout_s (" + std::to_string(p_.fix_timeout_s) +
              " s) must be > 0 and under the EKF's buffer_horizon_s (" +
              std::to_string(p_.ekf.buffer_horizon_s) + " s)");
  require(p_.fix_noise.position_floor_m >= 0.0 && p_.fix_noise.heading_floor_rad >= 0.0,
          "the visual fix noise floors must be >= 0");
  for (const auto& g : goals_)
    require(std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.theta),
            "a goal is not finite");
  for (double& h : view_headings_) {
    require(std::isfinite(h), "a view heading is not finite");
    h = common::wrapAngle(h);
  }
  const Eigen::Matrix3d c = 0.5 * (start_.cov + start_.cov.transpose());
  Eigen::LLT<Eigen::Matrix3d> llt(c);
  require(start_.cov.allFinite() && llt.info() == Eigen::Success,
          "the start covariance must be finite and positive definite");
  require(std::isfinite(start_.pose.x) && std::isfinite(start_.pose.y) &&
              std::isfinite(start_.pose.theta),
          "the start pose is not finite");
}

double LocalizationWalk::seconds(int64_t since) const {
  return static_cast<double>(now_ - since) * 1e-6;
}

void LocalizationWalk::enter(State s, int64_t utime) {
  state_ = s;
  state_since_ = utime;
}

bool LocalizationWalk::addOdometry(int64_t utime, const common::Pose2& odom_pose) {
  if (!ekf_.initialized()) {
    ekf_.initialize(utime, start_.pose, start_.cov, odom_pose);
    now_ = std::max(now_, utime);
    return true;
  }
  const bool ok = ekf_.addOdometry(utime, odom_pose);
  if (ok) now_ = std::max(now_, utime);
  return ok;
}

bool LocalizationWalk::imageArrived(int64_t request_id, int64_t image_utime) {
  // Any request of this stop will do: a late answer to the first is as good as the latest.
  if (state_ != State::kCapturing || request_id < first_request_of_stop_ ||
      request_id >= next_request_) {
    ++counters_.images_unmatched;
    return false;
  }
  current_.image_utime = image_utime;
  enter(State::kWaitingForFix, now_);
  return true;
}

bool LocalizationWalk::visualFix(int64_t utime, const common::PoseWithCovariance& fix,
                                 bool accepted) {
  if (state_ != State::kWaitingForFix || utime != current_.image_utime) {
    ++counters_.fixes_unmatched;
    return false;
  }
  current_.fix = fix;
  current_.fix_accepted = accepted;
  if (!accepted) {
    ++counters_.fixes_rejected_by_localizer;
    if (!lookAgain()) finishStop(FixOutcome::kRejectedByLocalizer);
    return true;
  }
  const fusion::UpdateResult r =
      ekf_.updatePose(utime, fusion::visualFixObservation(fix.pose, fix.cov, p_.fix_noise));
  using S = fusion::UpdateResult::Status;
  if (r.status == S::kAccepted || r.status == S::kRejected) current_.mahalanobis2 = r.mahalanobis2;
  if (r.status == S::kAccepted) {
    ++counters_.fixes_used;
    finishStop(FixOutcome::kUsed);
  } else if (r.status == S::kRejected) {
    ++counters_.fixes_gated;
    finishStop(FixOutcome::kGated);
  } else {
    ++counters_.fixes_invalid;
    finishStop(FixOutcome::kInvalid);
  }
  return true;
}

bool LocalizationWalk::lookAgain() {
  if (current_.views >= p_.max_views) return false;
  std::vector<double> untried;
  for (double h : view_headings_) {
    bool seen = false;
    for (double l : looked_) seen = seen || std::abs(common::angleDiff(h, l)) < 1e-6;
    if (!seen) untried.push_back(h);
  }
  if (untried.empty()) return false;
  // The least turn by default: a wall seen from too near is often the only thing wrong.
  current_.view_heading = choose_view_ ? choose_view_(pose(), untried, current_.goal.theta)
                                       : nearestViewHeading(untried, current_.view_heading);
  looked_.push_back(current_.view_heading);
  ++current_.views;
  ++counters_.extra_views;
  current_.fix.reset();
  current_.fix_accepted = false;
  current_.image_utime = -1;
  enter(State::kTurning, now_);
  return true;
}

void LocalizationWalk::finishStop(FixOutcome outcome) {
  current_.outcome = outcome;
  current_.utime = ekf_.utime();
  current_.fused = ekf_.pose();
  current_.fused_cov = ekf_.covariance();
  current_.odometry = ekf_.odometryOnly().pose;
  finished_ = current_;
  ++step_;
  if (step_ >= goals_.size()) {
    enter(State::kDone, now_);
    return;
  }
  current_ = WalkStopRecord{};
  current_.step = static_cast<int>(step_) + 1;
  current_.goal = goals_[step_];
  step_since_ = now_;
  enter(State::kDriving, now_);
}

WalkOutputs LocalizationWalk::step(int64_t utime) {
  now_ = std::max(now_, utime);
  WalkOutputs out;
  bool arrived = false;
  auto request = [&] {
    out.request_image = next_request_++;
    ++attempts_;
    enter(State::kCapturing, now_);
  };
  switch (state_) {
    case State::kWaitingForOdometry:
      if (!ekf_.initialized()) break;
      if (goals_.empty()) {
        enter(State::kDone, now_);
        break;
      }
      current_ = WalkStopRecord{};
      current_.step = 1;
      current_.goal = goals_.front();
      step_since_ = now_;
      enter(State::kDriving, now_);
      break;

    case State::kDriving:
      out.cmd = ctrl_.driveTo(pose(), current_.goal.x, current_.goal.y, &arrived);
      if (!arrived && seconds(step_since_) > p_.step_timeout_s) {
        // Blocked (or unreachable on this estimate): look from where the robot stands.
        ++counters_.steps_blocked;
        current_.reached = false;
        out.cmd = {};
        arrived = true;
      }
      if (arrived) {
        current_.view_heading = choose_view_
                                    ? choose_view_(pose(), view_headings_, current_.goal.theta)
                                    : nearestViewHeading(view_headings_, current_.goal.theta);
        looked_.assign(1, current_.view_heading);
        current_.views = 1;
        enter(State::kTurning, now_);
      }
      break;

    case State::kTurning:
      out.cmd = ctrl_.turnTo(pose(), current_.view_heading, &arrived);
      if (!arrived && seconds(state_since_) > p_.step_timeout_s) {
        out.cmd = {};
        arrived = true;
      }
      if (arrived) enter(State::kSettling, now_);
      break;

    case State::kSettling:
      if (seconds(state_since_) >= p_.settle_s) {
        attempts_ = 0;
        first_request_of_stop_ = next_request_;
        request();
      }
      break;

    case State::kCapturing:
      if (seconds(state_since_) > p_.capture_timeout_s) {
        if (attempts_ < p_.capture_attempts) {
          ++counters_.image_retries;
          request();
        } else {
          ++counters_.stops_without_image;
          finishStop(FixOutcome::kNoImage);
        }
      }
      break;

    case State::kWaitingForFix:
      if (seconds(state_since_) > p_.fix_timeout_s) {
        ++counters_.fixes_timed_out;
        finishStop(FixOutcome::kTimedOut);
      }
      break;

    case State::kDone:
      break;
  }
  if (finished_) {
    out.stop = std::move(finished_);
    finished_.reset();
  }
  return out;
}

std::string walkStopCsvHeader() {
  return "step,utime,image_utime,goal_x,goal_y,goal_theta,reached,view_heading,x,y,theta,"
         "cov_xx,cov_xy,cov_xt,cov_yy,cov_yt,cov_tt,odom_x,odom_y,odom_theta,"
         "fix_x,fix_y,fix_theta,fix_accepted,mahalanobis2,outcome,views";
}

std::string walkStopCsvLine(const WalkStopRecord& r) {
  std::ostringstream os;
  os << std::setprecision(10);
  const Eigen::Matrix3d& c = r.fused_cov;
  os << r.step << ',' << r.utime << ',' << r.image_utime << ',' << r.goal.x << ',' << r.goal.y
     << ',' << r.goal.theta << ',' << (r.reached ? 1 : 0) << ',' << r.view_heading << ','
     << r.fused.x << ',' << r.fused.y << ',' << r.fused.theta << ',' << c(0, 0) << ',' << c(0, 1)
     << ',' << c(0, 2) << ',' << c(1, 1) << ',' << c(1, 2) << ',' << c(2, 2) << ',' << r.odometry.x
     << ',' << r.odometry.y << ',' << r.odometry.theta << ',';
  if (r.fix) {
    os << r.fix->pose.x << ',' << r.fix->pose.y << ',' << r.fix->pose.theta << ','
       << (r.fix_accepted ? 1 : 0) << ',';
  } else {
    os << ",,,,";
  }
  if (r.mahalanobis2 >= 0.0) os << r.mahalanobis2;
  os << ',' << fixOutcomeName(r.outcome) << ',' << r.views;
  return os.str();
}

}  // namespace tether::explorer_robot
