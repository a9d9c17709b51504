#pragma once
// The base's planar laser range finder (paper 1.4.3): one 360° scan sees the world's walls and
// box edges and the explorers' three-plane targets (the fins of common::ThreePlaneTarget; the
// laser is mounted at the fins' height, above the explorer's body, so it never sees the body).
// "No return" (nothing in [range_min, range_max], or a dropout) is encoded as range 0, as in
// tether::laser_scan_t.
//
// Speed: each segment is rasterised over just the beams its angular extent covers (per-beam
// culling), so a scan costs O(segments + beams x depth complexity), not O(beams x segments).

#include <Eigen/Core>
#include <random>
#include <utility>
#include <vector>

#include "common/pose2.h"
#include "common/target_geometry.h"
#include "sim/laser_params.h"
#include "sim/world.h"

namespace tether::sim {

using Segment = std::pair<Eigen::Vector2d, Eigen::Vector2d>;

// Beam i at sensor.theta + angle_min + i * increment. Returns, per beam, the distance to the
// nearest segment along it, or +infinity when none is within max_range.
std::vector<double> castBeams(const std::vector<Segment>& segments, const common::Pose2& sensor,
                              double angle_min, double increment, int beams, double max_range);

// The fin segments of a three-plane target carried at `pose`.
std::vector<Segment> targetSegments(const common::ThreePlaneTarget& target,
                                    const common::Pose2& pose);

// One 360° scan from `sensor` (world pose of the laser; beam i at angle_min + i*increment,
// angle_min = -pi, increment = 2pi/beams, relative to the sensor heading). No return = 0.
// rng null: noiseless and no dropouts.
std::vector<float> simulateLaserScan(const World& world, const common::Pose2& sensor,
                                     const std::vector<common::Pose2>& targets,
                                     const LaserParams& params, std::mt19937_64* rng);

// The angle of beam 0 and the increment that simulateLaserScan uses.
double laserAngleMin();
double laserIncrement(const LaserParams& params);

}  // namespace tether::sim
