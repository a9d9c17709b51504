#include "experiments/experiment_walk.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "common/angle.h"
#include "common/waypoint_controller.h"
#include "experiments/experiment_stats.h"
#include "fusion/pose_ekf.h"
#include "fusion/visual_fix_noise.h"
#include "planner/random_poses.h"
#include "sim/simulation.h"

namespace tether::session {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json poseJson(const common::Pose2& p) { return {p.x, p.y, p.theta}; }

// A visual fix as the EKF takes it: the localizer's covariance with a floor for what its
// curvature does not know (model error), so one fix cannot collapse the filter.
common::PoseWithCovariance visualFix(const landmarks::LocalizationResult& r) {
  return fusion::visualFixObservation(r.pose, r.covariance);
}

// The map's viewing directions a walk can look in: those with 5 landmarks or more.
std::vector<double> walkHeadings(const landmarks::LandmarkMap& map) {
  std::vector<double> headings;
  for (const auto& h : map.headings) {
    if (h.landmarks.size() >= 5) headings.push_back(h.reference_theta);
  }
  if (headings.empty())
    throw std::runtime_error(
        "runRandomWalk: no viewing direction of the map has 5 landmarks or more (" +
        std::to_string(map.landmarkCount()) + " landmarks)");
  return headings;
}

double nearestHeading(const std::vector<double>& headings, double theta) {
  double best = headings.front();
  for (double h : headings) {
    if (std::abs(common::angleDiff(h, theta)) < std::abs(common::angleDiff(best, theta))) best = h;
  }
  return best;
}

// A walk "through the mapped environment" from walk->start: the first seed whose steps all stay
// in the area (else the last one tried, with a warning).
void planWalk(const TestArea& area, const ExperimentSpec& spec, WalkResult* walk) {
  planner::RandomWalkParams wp;
  wp.clearance = spec.clearance;
  for (uint32_t k = 0; k < 100; ++k) {
    walk->planned = planner::randomWalk(*area.floor, walk->start, spec.walk_steps, wp,
                                        spec.seed + 2000 + 31 * k);
    bool ok = true;
    Eigen::Vector2d from = walk->start.translation();
    for (const auto& p : walk->planned) {
      ok = ok && area.contains(p.translation());
      // The base's body blocks the way too (randomWalk knows only walls and obstacles).
      for (const auto& st : area.stations) {
        ok = ok && planner::pointSegmentDistance(st, from, p.translation()) >=
                       area.min_station_distance - 0.1;
      }
      from = p.translation();
    }
    if (ok) break;
    if (k == 99) walk->warning = "no walk found that stays in the mapped area; using the last one";
  }
}

// The world the walk runs in: the explorer at the walk's start, the base at its station.
sim::World walkWorld(const sim::World& world, const common::Pose2& start,
                     const common::Pose2& base) {
  sim::World w = world;
  w.explorer_start = start;
  w.base_start = base;
  return w;
}

sim::SimulationOptions walkSimulationOptions(const ExperimentSpec& spec) {
  sim::SimulationOptions so;
  so.seed = spec.seed + 4000;
  return so;
}

// The walking robot: the simulated explorer driven by the waypoint controller on its filtered
// pose, the base tracking it from one station, and the pose filter fed by odometry and
// accepted visual fixes.
class WalkRobot {
 public:
  WalkRobot(const landmarks::MapLocalizer& localizer, const NearestImageRetrieval* retrieval,
            const sim::World& world, const ExperimentSpec& spec, const common::Pose2& start,
            const std::vector<double>& headings)
      : localizer_(localizer),
        retrieval_(retrieval),
        headings_(headings),
        observer_(world, spec.seed + 3000),
        rng_(spec.seed + 5000),
        turn_error_(0.0, common::deg2rad(0.3)),
        station_(observer_.stationFor(start.translation())),
        so_(walkSimulationOptions(spec)),
        simu_(walkWorld(world, start, observer_.stationPose(station_)), so_) {
    odom_ = simu_.odometry(kExp).pose;
  }

  void settle(double seconds) {
    const int n = static_cast<int>(seconds * so_.physics_rate_hz);
    for (int i = 0; i < n; ++i) advance({});
  }

  // Drives to (x, y); false if it did not get there within a minute (blocked?).
  bool driveTo(double x, double y) {
    bool arrived = false;
    for (int i = 0; !arrived; ++i) {
      if (i > 60 * so_.physics_rate_hz) return false;
      advance(controller_.driveTo(controlPose(), x, y, &arrived));
    }
    return true;
  }

  void turnTo(double theta) {
    bool arrived = false;
    for (int i = 0; !arrived && i < 30 * so_.physics_rate_hz; ++i) {
      advance(controller_.turnTo(controlPose(), theta, &arrived));
    }
  }

  // One stop: the tracker's fix, one view localized (looking again in the other directions
  // when it is rejected) and the retrieval baseline; the filter is not updated yet.
  WalkStop measure(double nominal) {
    WalkStop s;
    s.nominal_heading = nominal;
    std::vector<std::vector<float>> scans;
    for (int k = 0; k < 3; ++k) scans.push_back(simu_.laserScan());
    s.tracker = observer_.trackerFromScans(scans, station_, controlPose().translation()).explorer;
    const cv::Mat image = simu_.renderExplorerCamera();
    s.utime = simu_.utime();
    s.truth = simu_.truePose(kExp);
    landmarks::LocalizeOptions o;
    o.heading_hint = nominal;
    s.vision = localizer_.localize(image, o);
    if (retrieval_) s.retrieval = retrieval_->query(image, nominal);
    s.look_again = s.vision;
    // Looking again: turned on the spot by 90, 180, 270 degrees (turns measured by odometry,
    // small errors), rendered without moving the walk's robot so that the walk stays the
    // paper's.
    std::vector<landmarks::LocalizationView> views{{image, 0.0}};
    for (int k = 1; k < 4 && !s.look_again.accepted; ++k) {
      const double off = k * common::kPi / 2;
      if (std::abs(common::angleDiff(nearestHeading(headings_, nominal + off), nominal + off)) >
          common::deg2rad(20.0))
        continue;  // a direction the map has not learned
      const common::Pose2 turned(s.truth.x, s.truth.y, s.truth.theta + off + turn_error_(rng_));
      views.push_back({observer_.image(turned, station_), off});
      s.look_again = localizer_.localizeViews(views, o);
      s.look_again_views = static_cast<int>(views.size());
    }
    return s;
  }

  // Paper: "Initially the odometry estimate is set to the value of the robot tracker
  // estimate". `first` must have a tracker fix.
  void startFilter(const WalkStop& first) {
    anchor_ = first.tracker->pose.compose(odom_.inverse());
    Eigen::Matrix3d cov0 = first.tracker->cov;
    cov0(0, 0) += 1e-6;
    cov0(1, 1) += 1e-6;
    cov0(2, 2) += 1e-6;
    ekf_.initialize(first.utime, first.tracker->pose, cov0, odom_);
  }

  // The stop's accepted visual fix into the filter; the filtered and odometry-only poses.
  void finish(WalkStop& s) {
    if (s.vision.accepted) s.fix_used = ekf_.updatePose(s.utime, visualFix(s.vision)).accepted();
    s.fused = ekf_.pose();
    s.fused_cov = ekf_.covariance();
    s.odometry = ekf_.odometryOnly().pose;
  }

 private:
  static constexpr sim::RobotId kExp = sim::RobotId::kExplorer;

  common::Pose2 controlPose() const { return anchor_.compose(odom_); }

  void advance(const common::VelocityCommand& c) {
    simu_.command(kExp, {c.v, c.omega});
    const sim::StepEvents ev = simu_.step();
    if (ev.odom_due) {
      const sim::OdometrySample s = simu_.takeOdometry(kExp);
      odom_ = s.pose;
      if (ekf_.initialized()) ekf_.addOdometry(s.utime, s.pose);
    }
  }

  const landmarks::MapLocalizer& localizer_;
  const NearestImageRetrieval* retrieval_;
  const std::vector<double>& headings_;
  ExperimentObserver observer_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> turn_error_;
  const int station_;
  const sim::SimulationOptions so_;
  sim::Simulation simu_;
  fusion::PoseEkf ekf_;
  common::Pose2 odom_;    // latest odometry sample
  common::Pose2 anchor_;  // world <- odometry frame, set at the start fix
  const common::WaypointController controller_;
};

}  // namespace

WalkResult runRandomWalk(const landmarks::MapLocalizer& localizer,
                         const NearestImageRetrieval* retrieval, const sim::World& world,
                         const TestArea& area, const ExperimentSpec& spec,
                         const std::function<void(int, int)>& progress) {
  if (!area.floor) throw std::invalid_argument("runRandomWalk: no floor map");
  const std::vector<double> headings = walkHeadings(localizer.map());
  WalkResult walk;
  const Eigen::Vector2d p0 = randomTestPositions(area, 1, spec.clearance, spec.seed + 1000).front();
  const double h0 = spec.evaluated_heading ? *spec.evaluated_heading : headings.front();
  walk.start = common::Pose2(p0.x(), p0.y(), h0);
  planWalk(area, spec, &walk);

  WalkRobot robot(localizer, retrieval, world, spec, walk.start, headings);
  robot.settle(0.5);
  WalkStop first = robot.measure(h0);
  if (!first.tracker) {
    throw std::runtime_error("runRandomWalk: the tracker does not see the start position (" +
                             std::to_string(p0.x()) + ", " + std::to_string(p0.y()) + ")");
  }
  robot.startFilter(first);
  robot.finish(first);
  walk.stops.push_back(first);
  for (size_t k = 0; k < walk.planned.size(); ++k) {
    const auto& goal = walk.planned[k];
    const bool reached = robot.driveTo(goal.x, goal.y);
    if (!reached)
      walk.warning = "step " + std::to_string(k + 1) + " did not reach its goal (blocked?)";
    // The step's own heading (a step may be a turn on the spot) decides the view.
    const double nominal = nearestHeading(headings, goal.theta);
    robot.turnTo(nominal);
    robot.settle(0.5);
    WalkStop s = robot.measure(nominal);
    s.reached = reached;
    robot.finish(s);
    walk.stops.push_back(s);
    if (progress) progress(static_cast<int>(k + 1), static_cast<int>(walk.planned.size()));
  }
  return walk;
}

WalkEnd walkEnd(const WalkResult& walk) {
  WalkEnd e;
  if (walk.stops.empty()) return e;
  const WalkStop& s = walk.stops.back();
  e.vision_accepted = s.vision.accepted;
  const double nan = kNaN;
  e.odometry_vs_truth = positionErrorCm(s.odometry, s.truth);
  e.fused_vs_truth = positionErrorCm(s.fused, s.truth);
  e.vision_vs_truth = positionErrorCm(s.vision.pose, s.truth);
  e.look_again_accepted = s.look_again.accepted;
  e.look_again_views = s.look_again_views;
  e.look_again_vs_truth = positionErrorCm(s.look_again.pose, s.truth);
  const bool nn = s.retrieval.index >= 0;
  e.retrieval_vs_truth = nn ? positionErrorCm(s.retrieval.pose, s.truth) : nan;
  e.retrieval_vs_tracker = nan;
  if (s.tracker) {
    if (nn) e.retrieval_vs_tracker = positionErrorCm(s.retrieval.pose, s.tracker->pose);
    e.tracker_vs_truth = positionErrorCm(s.tracker->pose, s.truth);
    e.odometry_vs_tracker = positionErrorCm(s.odometry, s.tracker->pose);
    e.fused_vs_tracker = positionErrorCm(s.fused, s.tracker->pose);
    e.vision_vs_tracker = positionErrorCm(s.vision.pose, s.tracker->pose);
    e.look_again_vs_tracker = positionErrorCm(s.look_again.pose, s.tracker->pose);
  } else {
    e.tracker_vs_truth = e.odometry_vs_tracker = e.fused_vs_tracker = e.vision_vs_tracker = nan;
    e.look_again_vs_tracker = nan;
  }
  // A rejected estimate is the search's centre, not a position: it has no error to report.
  if (!e.vision_accepted) e.vision_vs_truth = e.vision_vs_tracker = nan;
  if (!e.look_again_accepted) e.look_again_vs_truth = e.look_again_vs_tracker = nan;
  return e;
}

nlohmann::json toJson(const WalkEnd& e) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  return {{"odometry_vs_tracker_cm", num(e.odometry_vs_tracker)},
          {"vision_vs_tracker_cm", num(e.vision_vs_tracker)},
          {"fused_vs_tracker_cm", num(e.fused_vs_tracker)},
          {"odometry_vs_truth_cm", num(e.odometry_vs_truth)},
          {"vision_vs_truth_cm", num(e.vision_vs_truth)},
          {"fused_vs_truth_cm", num(e.fused_vs_truth)},
          {"nn_retrieval_vs_tracker_cm", num(e.retrieval_vs_tracker)},
          {"nn_retrieval_vs_truth_cm", num(e.retrieval_vs_truth)},
          {"tracker_vs_truth_cm", num(e.tracker_vs_truth)},
          {"vision_accepted", e.vision_accepted},
          {"look_again_vs_tracker_cm", num(e.look_again_vs_tracker)},
          {"look_again_vs_truth_cm", num(e.look_again_vs_truth)},
          {"look_again_accepted", e.look_again_accepted},
          {"look_again_views", e.look_again_views}};
}

nlohmann::json walkJson(const WalkResult& walk) {
  nlohmann::json j;
  j["start"] = poseJson(walk.start);
  j["planned"] = nlohmann::json::array();
  for (const auto& p : walk.planned) j["planned"].push_back(poseJson(p));
  j["stops"] = nlohmann::json::array();
  for (const auto& s : walk.stops) {
    nlohmann::json o;
    o["utime"] = s.utime;
    o["truth"] = poseJson(s.truth);
    o["nominal_heading"] = s.nominal_heading;
    o["tracker"] = s.tracker ? poseJson(s.tracker->pose) : nlohmann::json();
    o["odometry"] = poseJson(s.odometry);
    o["vision"] = poseJson(s.vision.pose);
    o["vision_accepted"] = s.vision.accepted;
    o["vision_reason"] = s.vision.reason;
    o["vision_log_likelihood_ratio"] = s.vision.log_likelihood_ratio;
    o["look_again"] = {{"pose", poseJson(s.look_again.pose)},
                       {"accepted", s.look_again.accepted},
                       {"views", s.look_again_views},
                       {"reason", s.look_again.reason}};
    o["fused"] = poseJson(s.fused);
    if (s.retrieval.index >= 0) o["nn_retrieval"] = poseJson(s.retrieval.pose);
    o["fix_used"] = s.fix_used;
    o["reached"] = s.reached;
    j["stops"].push_back(o);
  }
  if (!walk.warning.empty()) j["warning"] = walk.warning;
  return j;
}

}  // namespace tether::session
