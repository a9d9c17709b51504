#include "experiments/experiment_walk.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "common/angle.h"
#include "common/waypoint_controller.h"
#include "fusion/pose_ekf.h"
#include "fusion/visual_fix_noise.h"
#include "planner/random_poses.h"
#include "experiments/experiment_stats.h"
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

}  // namespace

WalkResult runRandomWalk(const landmarks::MapLocalizer& localizer,
                         const NearestImageRetrieval* retrieval, const sim::World& world,
                         const TestArea& area, const ExperimentSpec& spec,
                         const std::function<void(int, int)>& progress) {
  if (!area.floor) throw std::invalid_argument("runRandomWalk: no floor map");
  const auto& map = localizer.map();
  std::vector<double> headings;
  for (const auto& h : map.headings) {
    if (h.landmarks.size() >= 5) headings.push_back(h.reference_theta);
  }
  if (headings.empty())
    throw std::runtime_error(
        "runRandomWalk: no viewing direction of the map has 5 landmarks or more (" +
        std::to_string(map.landmarkCount()) + " landmarks)");
  auto nearestHeading = [&](double theta) {
    double best = headings.front();
    for (double h : headings) {
      if (std::abs(common::angleDiff(h, theta)) < std::abs(common::angleDiff(best, theta)))
        best = h;
    }
    return best;
  };

  WalkResult walk;
  const Eigen::Vector2d p0 = randomTestPositions(area, 1, spec.clearance, spec.seed + 1000).front();
  const double h0 = spec.evaluated_heading ? *spec.evaluated_heading : headings.front();
  walk.start = common::Pose2(p0.x(), p0.y(), h0);
  // A walk "through the mapped environment": the first seed whose steps all stay in the area.
  planner::RandomWalkParams wp;
  wp.clearance = spec.clearance;
  for (uint32_t k = 0; k < 100; ++k) {
    walk.planned = planner::randomWalk(*area.floor, walk.start, spec.walk_steps, wp,
                                       spec.seed + 2000 + 31 * k);
    bool ok = true;
    Eigen::Vector2d from = walk.start.translation();
    for (const auto& p : walk.planned) {
      ok = ok && area.contains(p.translation());
      // The base's body blocks the way too (randomWalk knows only walls and obstacles).
      for (const auto& st : area.stations) {
        ok = ok && planner::pointSegmentDistance(st, from, p.translation()) >=
                       area.min_station_distance - 0.1;
      }
      from = p.translation();
    }
    if (ok) break;
    if (k == 99) walk.warning = "no walk found that stays in the mapped area; using the last one";
  }

  ExperimentObserver observer(world, spec.seed + 3000);
  std::mt19937_64 rng(spec.seed + 5000);
  std::normal_distribution<double> turn_error(0.0, common::deg2rad(0.3));
  const int station = observer.stationFor(p0);
  sim::World w = world;
  w.explorer_start = walk.start;
  w.base_start = observer.stationPose(station);
  sim::SimulationOptions so;
  so.seed = spec.seed + 4000;
  sim::Simulation simu(w, so);
  const auto kExp = sim::RobotId::kExplorer;

  fusion::PoseEkf ekf;
  common::Pose2 odom = simu.odometry(kExp).pose;  // latest odometry sample
  common::Pose2 anchor;                           // world <- odometry frame, set at the start fix
  auto controlPose = [&] { return anchor.compose(odom); };
  auto advance = [&](const common::VelocityCommand& c) {
    simu.command(kExp, {c.v, c.omega});
    const sim::StepEvents ev = simu.step();
    if (ev.odom_due) {
      const sim::OdometrySample s = simu.takeOdometry(kExp);
      odom = s.pose;
      if (ekf.initialized()) ekf.addOdometry(s.utime, s.pose);
    }
  };
  auto settle = [&](double seconds) {
    const int n = static_cast<int>(seconds * so.physics_rate_hz);
    for (int i = 0; i < n; ++i) advance({});
  };

  auto measure = [&](double nominal) {
    WalkStop s;
    s.nominal_heading = nominal;
    std::vector<std::vector<float>> scans;
    for (int k = 0; k < 3; ++k) scans.push_back(simu.laserScan());
    s.tracker = observer.trackerFromScans(scans, station, controlPose().translation()).explorer;
    const cv::Mat image = simu.renderExplorerCamera();
    s.utime = simu.utime();
    s.truth = simu.truePose(kExp);
    landmarks::LocalizeOptions o;
    o.heading_hint = nominal;
    s.vision = localizer.localize(image, o);
    if (retrieval) s.retrieval = retrieval->query(image, nominal);
    s.look_again = s.vision;
    // Looking again: turned on the spot by 90, 180, 270 degrees (turns measured by odometry,
    // small errors), rendered without moving the walk's robot so that the walk stays the
    // paper's.
    std::vector<landmarks::LocalizationView> views{{image, 0.0}};
    for (int k = 1; k < 4 && !s.look_again.accepted; ++k) {
      const double off = k * common::kPi / 2;
      if (std::abs(common::angleDiff(nearestHeading(nominal + off), nominal + off)) >
          common::deg2rad(20.0))
        continue;  // a direction the map has not learned
      const common::Pose2 turned(s.truth.x, s.truth.y, s.truth.theta + off + turn_error(rng));
      views.push_back({observer.image(turned, station), off});
      s.look_again = localizer.localizeViews(views, o);
      s.look_again_views = static_cast<int>(views.size());
    }
    return s;
  };

  settle(0.5);
  WalkStop first = measure(h0);
  if (!first.tracker) {
    throw std::runtime_error("runRandomWalk: the tracker does not see the start position (" +
                             std::to_string(p0.x()) + ", " + std::to_string(p0.y()) + ")");
  }
  // Paper: "Initially the odometry estimate is set to the value of the robot tracker estimate".
  anchor = first.tracker->pose.compose(odom.inverse());
  Eigen::Matrix3d cov0 = first.tracker->cov;
  cov0(0, 0) += 1e-6;
  cov0(1, 1) += 1e-6;
  cov0(2, 2) += 1e-6;
  ekf.initialize(first.utime, first.tracker->pose, cov0, odom);
  auto finish = [&](WalkStop& s) {
    if (s.vision.accepted) s.fix_used = ekf.updatePose(s.utime, visualFix(s.vision)).accepted();
    s.fused = ekf.pose();
    s.fused_cov = ekf.covariance();
    s.odometry = ekf.odometryOnly().pose;
  };
  finish(first);
  walk.stops.push_back(first);

  const common::WaypointController controller;
  for (size_t k = 0; k < walk.planned.size(); ++k) {
    const auto& goal = walk.planned[k];
    bool arrived = false, reached = true;
    for (int i = 0; !arrived; ++i) {
      if (i > 60 * so.physics_rate_hz) {
        reached = false;
        walk.warning = "step " + std::to_string(k + 1) + " did not reach its goal (blocked?)";
        break;
      }
      advance(controller.driveTo(controlPose(), goal.x, goal.y, &arrived));
    }
    // The step's own heading (a step may be a turn on the spot) decides the view.
    const double nominal = nearestHeading(goal.theta);
    arrived = false;
    for (int i = 0; !arrived && i < 30 * so.physics_rate_hz; ++i) {
      advance(controller.turnTo(controlPose(), nominal, &arrived));
    }
    settle(0.5);
    WalkStop s = measure(nominal);
    s.reached = reached;
    finish(s);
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
