#pragma once
// What the robots sense when the explorer stands at a test position (paper §1.6: "navigating the
// robot to a series of random positions and acquiring image- and tracker-based pose
// estimates"): the explorer camera's image at the true pose, with per-image gain, offset and
// sensor noise as the simulator draws them (so a test image never equals a training image), and
// the tracker's estimate: the base, standing at the base station of the room the explorer is
// in, takes a laser scan of the three-plane target, the real laser tracker finds it, and eq. 1.1
// turns the triplet into the explorer's pose. The truth is used only to place the robots.

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "common/tracker_relation.h"
#include "sim/world.h"
#include "tracker/laser_target_tracker.h"

namespace tether::experiments {

struct TrackerFix {
  std::optional<common::PoseWithCovariance> explorer;  // eq. 1.1 with the base pose below
  common::Pose2 base;                                  // the base pose used
  int station = -1;                                    // index into world.rooms
  std::string reason;                                  // why there is no fix
};

struct ObserverOptions {
  double gain_jitter = 0.08;   // per-image gain ~ 1 + N(0, gain_jitter^2) (as the simulator)
  double offset_jitter = 6.0;  // grey levels
  double image_noise = 2.0;    // grey levels per pixel
  bool draw_base = true;       // the base robot stands at its station in the explorer's view
  int scans_per_fix = 1;       // laser scans averaged into one tracker fix
};

class ExperimentObserver {
 public:
  // Throws std::invalid_argument if the world has no rooms.
  ExperimentObserver(sim::World world, uint64_t seed, const ObserverOptions& options = {});

  const sim::World& world() const { return world_; }

  // The base station that serves `p`: the room containing it if the base there sees it, else
  // the nearest station with a line of sight, else the room's (or the first) station.
  int stationFor(const Eigen::Vector2d& p) const;
  common::Pose2 stationPose(int station) const;

  // The explorer camera's image with the robot at `explorer` (true pose) and the base at
  // station `station` (-1: stationFor).
  cv::Mat image(const common::Pose2& explorer, int station = -1);
  // The tracker's estimate of the explorer at `explorer` (true pose), from a simulated scan.
  TrackerFix trackerFix(const common::Pose2& explorer, int station = -1);
  // The same from given scans (beams as sim::simulateLaserScan) taken by the base at `station`;
  // `expected` (world) is where the base expects the explorer (its own estimate).
  TrackerFix trackerFromScans(const std::vector<std::vector<float>>& scans, int station,
                              const Eigen::Vector2d& expected) const;

 private:
  sim::World world_;
  ObserverOptions options_;
  tracker::LaserTargetTracker tracker_;
  std::mt19937_64 rng_camera_, rng_laser_;
  // Scene time of the next image: the people of a changed scene walk on between views.
  double scene_time_s_ = 0.0;
};

}  // namespace tether::experiments
