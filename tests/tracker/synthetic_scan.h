#pragma once
// Scans for tracker tests: the simulator's beam caster (sim/laser_model.h) over hand-placed
// segments (walls, boxes, decoys) and three-plane targets, with seeded range noise.

#include <random>
#include <vector>

#include "common/angle.h"
#include "common/target_geometry.h"
#include "sim/laser_model.h"
#include "tracker/laser_scan.h"

namespace tether::testing {

struct ScanScene {
  std::vector<sim::Segment> segments;
  void addTarget(const common::Pose2& pose) {
    for (auto& s : sim::targetSegments(common::ThreePlaneTarget{}, pose)) segments.push_back(s);
  }
  void addWall(Eigen::Vector2d a, Eigen::Vector2d b) { segments.emplace_back(a, b); }
  void addBox(Eigen::Vector2d c, double w, double h) {
    const Eigen::Vector2d p0 = c + Eigen::Vector2d(-w / 2, -h / 2),
                          p1 = c + Eigen::Vector2d(w / 2, -h / 2),
                          p2 = c + Eigen::Vector2d(w / 2, h / 2),
                          p3 = c + Eigen::Vector2d(-w / 2, h / 2);
    addWall(p0, p1);
    addWall(p1, p2);
    addWall(p2, p3);
    addWall(p3, p0);
  }
};

// A scan of `beams` over [angle_min, angle_min + beams * increment) from the origin.
inline tracker::LaserScan scanScene(const ScanScene& scene, std::mt19937_64* rng, int beams = 4096,
                                    double sigma = 0.003, double angle_min = -common::kPi,
                                    double fov = 2 * common::kPi, double range_max = 12.0) {
  const double inc = fov / beams;
  const auto d =
      sim::castBeams(scene.segments, common::Pose2(0, 0, 0), angle_min, inc, beams, range_max);
  std::vector<float> r(beams, 0.0f);
  std::normal_distribution<double> n(0.0, sigma);
  for (int i = 0; i < beams; ++i) {
    if (d[i] < 0.05 || d[i] > range_max) continue;
    r[i] = static_cast<float>(d[i] + (rng ? n(*rng) : 0.0));
  }
  return tracker::LaserScan::uniform(std::move(r), angle_min, inc, 0.05, range_max);
}

}  // namespace tether::testing
