#include "experiments/experiment_walk.h"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "common/angle.h"
#include "experiments/experiment_stats.h"
#include "experiments/experiment_walk_filter.h"
#include "explorer_robot/localization_walk.h"
#include "planner/random_poses.h"
#include "sim/simulation.h"

namespace tether::experiments {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json poseJson(const common::Pose2& p) { return {p.x, p.y, p.theta}; }

double medianOf(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The peer's errors at the last stop `s` into *e (NaN where it was rejected or has no
// reference).
void peerEnd(const WalkStop& s, WalkEnd* e) {
  e->has_peer = s.peer.has_value();
  e->peer_vs_tracker = e->peer_vs_truth = e->peer_fused_vs_tracker = e->peer_fused_vs_truth = kNaN;
  if (!s.peer) return;
  const WalkPeerStop& p = *s.peer;
  e->peer_accepted = p.fix.accepted;
  e->peer_fused_vs_truth = positionErrorCm(p.fused, s.truth);
  if (s.tracker) e->peer_fused_vs_tracker = positionErrorCm(p.fused, s.tracker->pose);
  if (!p.fix.accepted) return;
  e->peer_vs_truth = positionErrorCm(p.fix.pose, s.truth);
  if (s.tracker) e->peer_vs_tracker = positionErrorCm(p.fix.pose, s.tracker->pose);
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

// The simulated robots of the walk: the explorer's body and odometry, the base's laser from
// one station, and what the experiment measures at a stop (the tracker's estimate, the image
// localized, the retrieval baseline, the peer, the views looking again).
class WalkRig {
 public:
  WalkRig(const localization::MapLocalizer& localizer, const NearestImageRetrieval* retrieval,
          const features::FeatureLocalizer* peer, const sim::World& world,
          const ExperimentSpec& spec, const common::Pose2& start,
          const std::vector<double>& headings)
      : localizer_(localizer),
        retrieval_(retrieval),
        peer_(peer),
        headings_(headings),
        observer_(world, spec.seed + 3000),
        rng_(spec.seed + 5000),
        turn_error_(0.0, common::deg2rad(0.3)),
        station_(observer_.stationFor(start.translation())),
        so_(walkSimulationOptions(spec)),
        simu_(walkWorld(world, start, observer_.stationPose(station_)), so_) {}

  double seconds() const { return simu_.time(); }

  // One physics step under `cmd`; the odometry sample when one fell due.
  std::optional<sim::OdometrySample> advance(const common::VelocityCommand& cmd) {
    simu_.command(kExp, {cmd.v, cmd.omega});
    if (!simu_.step().odom_due) return std::nullopt;
    return simu_.takeOdometry(kExp);
  }

  // Stands still for `seconds`; the last odometry sample.
  sim::OdometrySample settle(double seconds) {
    sim::OdometrySample last;
    const int n = static_cast<int>(seconds * so_.physics_rate_hz);
    for (int i = 0; i < n; ++i) {
      if (auto s = advance({})) last = *s;
    }
    return last;
  }

  // The tracker's estimate from three scans; `expected` (world) is where the robot believes
  // it stands.
  std::optional<common::PoseWithCovariance> trackerFix(const Eigen::Vector2d& expected) {
    std::vector<std::vector<float>> scans;
    for (int k = 0; k < 3; ++k) scans.push_back(simu_.laserScan());
    return observer_.trackerFromScans(scans, station_, expected).explorer;
  }

  // One stop, the robot facing `view` (its estimate `estimate`): the tracker's fix (`tracker`
  // when given), one view localized (looking again in the other directions when it is
  // rejected), the retrieval baseline and the peer's fix of the same view.
  WalkStop measure(double view, const common::Pose2& estimate,
                   const std::optional<common::PoseWithCovariance>& tracker) {
    WalkStop s;
    s.nominal_heading = view;
    s.tracker = tracker ? tracker : trackerFix(estimate.translation());
    const cv::Mat image = simu_.renderExplorerCamera();
    s.utime = simu_.utime();
    s.truth = simu_.truePose(kExp);
    localization::LocalizeOptions o;
    o.heading_hint = view;
    const auto t0 = std::chrono::steady_clock::now();
    s.vision = localizer_.localize(image, o);
    s.seconds_vision = secondsSince(t0);
    if (retrieval_) s.retrieval = retrieval_->query(image, view);
    if (peer_) {
      s.peer.emplace();
      const auto t1 = std::chrono::steady_clock::now();
      s.peer->fix = peer_->localize(localizer_.undistorted(image), view);
      s.peer->seconds = secondsSince(t1);
    }
    lookAgain(image, o, &s);
    return s;
  }

 private:
  static constexpr sim::RobotId kExp = sim::RobotId::kExplorer;

  static double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  // Beyond the paper, where the view is rejected: turned on the spot by 90, 180, 270 degrees
  // (small turn errors), rendered without moving the mission's robot so that the walk stays
  // the paper's; the views fused.
  void lookAgain(const cv::Mat& image, const localization::LocalizeOptions& o, WalkStop* s) {
    s->look_again = s->vision;
    std::vector<localization::LocalizationView> views{{image, 0.0}};
    for (int k = 1; k < 4 && !s->look_again.accepted; ++k) {
      const double turn = k * common::kPi / 2, heading = s->nominal_heading + turn;
      const double known = explorer_robot::nearestViewHeading(headings_, heading);
      if (std::abs(common::angleDiff(known, heading)) > common::deg2rad(20.0))
        continue;  // a direction the map has not learned
      const common::Pose2 turned(s->truth.x, s->truth.y, s->truth.theta + turn + turn_error_(rng_));
      views.push_back({observer_.image(turned, station_), turn});
      s->look_again = localizer_.localizeViews(views, o);
      s->look_again_views = static_cast<int>(views.size());
    }
  }

  const localization::MapLocalizer& localizer_;
  const NearestImageRetrieval* retrieval_;
  const features::FeatureLocalizer* peer_;
  const std::vector<double>& headings_;
  ExperimentObserver observer_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> turn_error_;
  const int station_;
  const sim::SimulationOptions so_;
  sim::Simulation simu_;
};

// Paper: "Initially the odometry estimate is set to the value of the robot tracker estimate":
// the mission's filter starts there (a floor keeps the covariance positive definite).
common::PoseWithCovariance startBelief(const common::PoseWithCovariance& tracker) {
  common::PoseWithCovariance start = tracker;
  start.cov += Eigen::Matrix3d::Identity() * 1e-6;
  return start;
}

// The mission's route: a first stop where the robot stands (the view at the start, heading
// `h0`), then the planned steps.
std::vector<common::Pose2> missionGoals(const common::Pose2& start_estimate, double h0,
                                        const std::vector<common::Pose2>& planned) {
  std::vector<common::Pose2> goals{common::Pose2(start_estimate.x, start_estimate.y, h0)};
  goals.insert(goals.end(), planned.begin(), planned.end());
  return goals;
}

// The stop the mission has just completed, as the experiment reports it: `measured` is what
// the experiment measured at the stop's image.
WalkStop reportedStop(WalkStop measured, const explorer_robot::WalkStopRecord& r) {
  measured.nominal_heading = r.view_heading;
  measured.fused = r.fused;
  measured.fused_cov = r.fused_cov;
  measured.odometry = r.odometry;
  measured.fix_used = r.outcome == explorer_robot::FixOutcome::kUsed;
  measured.fix_outcome = explorer_robot::fixOutcomeName(r.outcome);
  measured.reached = r.reached;
  return measured;
}

// The peer's fix of the stop's image into the peer's EKF, its outcome and estimate on the stop.
void followPeer(FollowingWalkFilter& filter, WalkStop* s) {
  if (!s->peer) return;
  WalkPeerStop& p = *s->peer;
  const explorer_robot::FixOutcome outcome =
      filter.visualFix(s->utime, {p.fix.pose, p.fix.covariance}, p.fix.accepted);
  p.fix_used = outcome == explorer_robot::FixOutcome::kUsed;
  p.fix_outcome = explorer_robot::fixOutcomeName(outcome);
  p.fused = filter.ekf().pose();
  p.fused_cov = filter.ekf().covariance();
}

// Runs the mission to its end on the rig: odometry in, commands out, each image it asks for
// rendered, measured and its fix handed back at once (the localizer runs in-process). The
// peer's EKF follows: the same odometry, the peer's fixes.
void runMission(explorer_robot::LocalizationWalk& mission, FollowingWalkFilter& peer_filter,
                WalkRig& rig, const common::PoseWithCovariance& start_fix, WalkResult* walk,
                const std::function<void(int, int)>& progress) {
  // Each stop is bounded by the mission's own timeouts; this only guards against a mission
  // that never ends.
  const double limit_s = rig.seconds() + 300.0 * mission.stepCount();
  common::VelocityCommand cmd;
  std::optional<WalkStop> measured;
  while (!mission.done()) {
    if (rig.seconds() > limit_s)
      throw std::runtime_error("runRandomWalk: the mission did not end within " +
                               std::to_string(limit_s) + " s of simulation time (" +
                               std::to_string(mission.stepsDone()) + " of " +
                               std::to_string(mission.stepCount()) + " stops)");
    const std::optional<sim::OdometrySample> odom = rig.advance(cmd);
    if (!odom) continue;
    mission.addOdometry(odom->utime, odom->pose);
    peer_filter.addOdometry(odom->utime, odom->pose);
    const explorer_robot::WalkOutputs out = mission.step(odom->utime);
    cmd = out.cmd;
    if (out.request_image) {
      // Stop 0 is the start: its tracker estimate is the one the filter started from.
      const bool first = walk->stops.empty();
      measured = rig.measure(mission.viewHeading(), mission.pose(),
                             first ? std::make_optional(start_fix) : std::nullopt);
      mission.imageArrived(*out.request_image, measured->utime);
      const localization::LocalizationResult& v = measured->vision;
      mission.visualFix(measured->utime, {v.pose, v.covariance}, v.accepted);
      followPeer(peer_filter, &*measured);
    }
    if (!out.stop) continue;
    assert(measured && "every stop of the in-process mission has its image");
    walk->stops.push_back(reportedStop(std::move(*measured), *out.stop));
    measured.reset();
    const int step = static_cast<int>(walk->stops.size()) - 1;
    if (!out.stop->reached)
      walk->warning = "step " + std::to_string(step) + " did not reach its goal (blocked?)";
    if (progress && step > 0) progress(step, static_cast<int>(walk->planned.size()));
  }
}

}  // namespace

WalkResult runRandomWalk(const localization::MapLocalizer& localizer,
                         const NearestImageRetrieval* retrieval,
                         const features::FeatureLocalizer* peer, const sim::World& world,
                         const TestArea& area, const ExperimentSpec& spec,
                         const std::function<void(int, int)>& progress) {
  if (!area.floor) throw std::invalid_argument("runRandomWalk: no floor map");
  const std::vector<double> headings = walkHeadings(localizer.map());
  WalkResult walk;
  const Eigen::Vector2d p0 = randomTestPositions(area, 1, spec.clearance, spec.seed + 1000).front();
  const double h0 = spec.evaluated_heading ? *spec.evaluated_heading : headings.front();
  walk.start = common::Pose2(p0.x(), p0.y(), h0);
  planWalk(area, spec, &walk);

  WalkRig rig(localizer, retrieval, peer, world, spec, walk.start, headings);
  const sim::OdometrySample odom = rig.settle(0.5);
  const std::optional<common::PoseWithCovariance> start_fix =
      rig.trackerFix(odom.pose.translation());
  if (!start_fix) {
    throw std::runtime_error("runRandomWalk: the tracker does not see the start position (" +
                             std::to_string(p0.x()) + ", " + std::to_string(p0.y()) + ")");
  }
  // The mission as tether-explorer --single-robot runs it, one view per stop (the paper's).
  const explorer_robot::LocalizationWalkParams params;
  explorer_robot::LocalizationWalk mission(missionGoals(start_fix->pose, h0, walk.planned),
                                           headings, startBelief(*start_fix), params);
  FollowingWalkFilter peer_filter(params, startBelief(*start_fix));
  mission.addOdometry(odom.utime, odom.pose);
  peer_filter.addOdometry(odom.utime, odom.pose);
  runMission(mission, peer_filter, rig, *start_fix, &walk, progress);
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
  peerEnd(s, &e);
  return e;
}

WalkTally tetherTally(const WalkResult& walk) {
  WalkTally t;
  std::vector<double> ms;
  for (const auto& s : walk.stops) {
    ++t.stops;
    t.accepted += s.vision.accepted;
    t.fixes_used += s.fix_used;
    ms.push_back(1000.0 * s.seconds_vision);
  }
  t.ms_per_image = medianOf(ms);
  return t;
}

WalkTally peerTally(const WalkResult& walk) {
  WalkTally t;
  std::vector<double> ms;
  for (const auto& s : walk.stops) {
    if (!s.peer) continue;
    ++t.stops;
    t.accepted += s.peer->fix.accepted;
    t.fixes_used += s.peer->fix_used;
    ms.push_back(1000.0 * s.peer->seconds);
  }
  t.ms_per_image = medianOf(ms);
  return t;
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
          {"look_again_views", e.look_again_views},
          {"features_vs_tracker_cm", num(e.peer_vs_tracker)},
          {"features_vs_truth_cm", num(e.peer_vs_truth)},
          {"features_fused_vs_tracker_cm", num(e.peer_fused_vs_tracker)},
          {"features_fused_vs_truth_cm", num(e.peer_fused_vs_truth)},
          {"features_accepted", e.has_peer ? nlohmann::json(e.peer_accepted) : nlohmann::json()}};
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
    o["fix_outcome"] = s.fix_outcome;
    o["vision_ms"] = 1000.0 * s.seconds_vision;
    o["reached"] = s.reached;
    if (s.peer) {
      const WalkPeerStop& p = *s.peer;
      o["features"] = {{"pose", poseJson(p.fix.pose)}, {"accepted", p.fix.accepted},
                       {"reason", p.fix.reason},       {"inliers", p.fix.inliers},
                       {"rms_px", p.fix.rms_px},       {"ms", 1000.0 * p.seconds},
                       {"fused", poseJson(p.fused)},   {"fix_used", p.fix_used},
                       {"fix_outcome", p.fix_outcome}};
    }
    j["stops"].push_back(o);
  }
  if (!walk.warning.empty()) j["warning"] = walk.warning;
  return j;
}

}  // namespace tether::experiments
