#include "experiments/experiment_observer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "sim/camera_renderer.h"
#include "sim/laser_model.h"
#include "tracker/laser_scan.h"

namespace tether::experiments {

ExperimentObserver::ExperimentObserver(sim::World world, uint64_t seed,
                                       const ObserverOptions& options)
    : world_(std::move(world)),
      options_(options),
      // Configured, as tether-base is, for the scanner the world's profile simulates.
      tracker_(tracker::LaserTrackerParams::forScanner(world_.laser.errors.enabled ? "accurange4000"
                                                                                   : "exact")),
      rng_camera_(seed * 2654435761ULL + 11),
      rng_laser_(seed * 2654435761ULL + 23) {
  if (world_.rooms.empty()) {
    throw std::invalid_argument("ExperimentObserver: world '" + world_.name + "' has no rooms");
  }
  if (options_.scans_per_fix < 1) {
    throw std::invalid_argument("ExperimentObserver: scans_per_fix must be >= 1");
  }
}

common::Pose2 ExperimentObserver::stationPose(int station) const {
  return world_.rooms.at(station).base_station;
}

int ExperimentObserver::stationFor(const Eigen::Vector2d& p) const {
  const int room = world_.roomAt(p);
  auto sees = [&](int s) { return world_.lineOfSight(stationPose(s).translation(), p); };
  if (room >= 0 && sees(room)) return room;
  int best = -1;
  double best_d = 1e18;
  for (int s = 0; s < static_cast<int>(world_.rooms.size()); ++s) {
    const double d = (stationPose(s).translation() - p).norm();
    if (sees(s) && d < best_d) {
      best = s;
      best_d = d;
    }
  }
  if (best >= 0) return best;
  return room >= 0 ? room : 0;
}

cv::Mat ExperimentObserver::image(const common::Pose2& explorer, int station) {
  if (station < 0) station = stationFor(explorer.translation());
  std::vector<sim::RobotBody> bodies;
  if (options_.draw_base) bodies.push_back(sim::robotBody(world_.base, stationPose(station)));
  sim::RenderEffects fx = sim::jitteredEffects(options_.gain_jitter, options_.offset_jitter,
                                               options_.image_noise, rng_camera_);
  fx.time_s = scene_time_s_;
  scene_time_s_ += 4.0;  // s a robot takes to turn or drive to its next view
  return sim::renderCamera(world_, explorer, world_.explorer_camera, bodies, fx, &rng_camera_);
}

TrackerFix ExperimentObserver::trackerFix(const common::Pose2& explorer, int station) {
  if (station < 0) station = stationFor(explorer.translation());
  std::vector<std::vector<float>> scans;
  for (int k = 0; k < options_.scans_per_fix; ++k) {
    scans.push_back(sim::simulateLaserScan(world_, stationPose(station), {explorer}, world_.laser,
                                           &rng_laser_));
  }
  return trackerFromScans(scans, station, explorer.translation());
}

TrackerFix ExperimentObserver::trackerFromScans(const std::vector<std::vector<float>>& scans,
                                                int station,
                                                const Eigen::Vector2d& expected) const {
  TrackerFix fix;
  fix.station = station;
  fix.base = stationPose(station);
  fix.reason = scans.empty() ? "no_scan" : "";
  // The base predicts where to look from the explorer's own estimate; a generous gate stands
  // for that estimate's error, and the whole scan is searched if the gated search fails.
  tracker::LaserPrediction pred;
  pred.position = fix.base.inverseTransformPoint(expected);
  pred.gate_radius = 0.5;
  std::vector<tracker::TrackerDetection> dets;
  for (const auto& ranges : scans) {
    const tracker::LaserScan scan = tracker::LaserScan::uniform(
        ranges, sim::laserAngleMin(world_.laser), sim::laserIncrement(world_.laser),
        world_.laser.range_min, world_.laser.range_max);
    tracker::TrackerResult res = tracker_.detect(scan, pred);
    if (!res) res = tracker_.detect(scan);
    if (res) {
      dets.push_back(*res.detection);
    } else {
      fix.reason = res.reason;
    }
  }
  if (dets.empty()) return fix;
  // Average the triplets (independent scan noise), as the base does for a still explorer.
  const tracker::TrackerDetection mean = tracker::averageDetections(dets);
  common::PoseWithCovariance base;
  base.pose = fix.base;
  fix.explorer = common::explorerFromBase(base, mean.triplet, mean.cov);
  fix.reason.clear();
  return fix;
}

}  // namespace tether::experiments
