#pragma once
// Where an interrupted mapping session stood, read from its log: what each process needs to
// continue it (tether-session --resume). The simulated world goes on from the last recorded
// simulation time with the robots at their last true poses; the base stands at the station it
// last tracked from, with its last pose estimate and covariance (what it published in TRACKER);
// the explorer starts from its last fused estimate, its odometry-only estimate from where that
// one was. The explorer's capture index says which captures are taken; no process keeps any
// other state across the restart.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "session/session_log.h"

namespace tether::session {

struct ResumePoint {
  int64_t sim_utime = 0;  // us: the world's clock goes on from here
  common::Pose2 base_truth, explorer_truth;
  common::Pose2 base_pose;  // the base's estimate
  Eigen::Matrix3d base_cov = Eigen::Matrix3d::Zero();
  int station = 0;
  common::Pose2 explorer_pose, explorer_odometry;
};

// A second passes in the world between the last recorded moment and the resumed start, so that
// no message of the new run carries the time of one recorded before.
constexpr int64_t kResumeGapUs = 1000000;

// The resume point of a session log. Throws std::runtime_error when the log holds no truth (the
// session never ran; start it again instead). Estimates the log lacks (a base that never
// tracked, an explorer that never published) fall back on the true poses.
ResumePoint resumePoint(const SessionLog& log);

// True when DIR's summary says its plan was done: nothing is left to resume.
bool sessionFinished(const std::string& dir);

// X,Y,THETA_DEG as the processes' --start options take it.
std::string poseArg(const common::Pose2& p);
// SX,SY,STHETA_DEG: the standard deviations of a covariance, as tether-base --base-sigma.
std::string sigmaArg(const Eigen::Matrix3d& cov);

}  // namespace tether::session
