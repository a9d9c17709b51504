#include "session/resume_point.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "common/angle.h"
#include "common/lcm_convert.h"

namespace tether::session {

namespace {
// How far the wheels took the explorer after `utime`, by its odometry messages: a robot whose
// process died goes on a little under its last command, which its estimates never saw.
// Identity when the odometry after `utime` is not of the same run (a jump: another part's
// frame).
common::Pose2 movedSince(const std::vector<TimedPose>& odometry, int64_t utime) {
  constexpr int64_t kNear = 200000;  // us: the odometry sample of the estimate's time
  constexpr double kMaxMove = 1.0;   // m: more is no coasting robot
  auto it = std::lower_bound(odometry.begin(), odometry.end(), utime,
                             [](const TimedPose& p, int64_t t) { return p.utime < t; });
  if (it == odometry.end() || std::llabs(it->utime - utime) > kNear) return {};
  const common::Pose2 moved = it->pose.between(odometry.back().pose);
  return moved.translation().norm() <= kMaxMove ? moved : common::Pose2{};
}
}  // namespace

ResumePoint resumePoint(const SessionLog& log) {
  if (log.truth_explorer.empty() || log.truth_base.empty())
    throw std::runtime_error(
        "the session's log holds no simulated truth: the session never ran; start it again");
  ResumePoint r;
  r.sim_utime = std::max(log.truth_explorer.back().utime, log.truth_base.back().utime);
  r.base_truth = log.truth_base.back().pose;
  r.explorer_truth = log.truth_explorer.back().pose;
  r.station = log.base_station;
  r.base_pose = r.base_truth;
  if (!log.tracker.empty()) {
    const auto& t = log.tracker.back();
    r.base_pose = common::fromLcm(t.base_pose);
    r.base_cov = common::covFromArray(t.base_cov);
  }
  r.explorer_pose = r.explorer_odometry = r.explorer_truth;
  if (!log.explorer_poses.empty()) {
    const auto& e = log.explorer_poses.back();
    const common::Pose2 moved = movedSince(log.odometry_explorer, e.utime);
    r.explorer_pose = common::fromLcm(e.pose).compose(moved);
    r.explorer_odometry = common::fromLcm(e.odometry_pose).compose(moved);
  }
  return r;
}

bool sessionFinished(const std::string& dir) {
  std::ifstream in(std::filesystem::path(dir) / "summary.json");
  if (!in) return false;
  try {
    return nlohmann::json::parse(in).value("stopped_because", "") == "plan done";
  } catch (const nlohmann::json::exception&) {
    return false;  // a damaged summary: the log decides
  }
}

std::string poseArg(const common::Pose2& p) {
  std::ostringstream o;
  o.precision(10);
  o << p.x << "," << p.y << "," << common::rad2deg(p.theta);
  return o.str();
}

std::string sigmaArg(const Eigen::Matrix3d& cov) {
  auto sd = [&](int i) { return std::sqrt(std::max(0.0, cov(i, i))); };
  std::ostringstream o;
  o.precision(10);
  o << sd(0) << "," << sd(1) << "," << common::rad2deg(sd(2));
  return o.str();
}

}  // namespace tether::session
