#pragma once
// Random test poses and random walks over the free space of a floor (seeded, repeatable).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "common/pose2.h"
#include "planner/floor_map.h"

namespace tether::planner {

// n poses uniform over the free space (rooms minus obstacles, at least `clearance` from
// everything blocking), headings uniform in (-pi, pi]; rejection sampling over the rooms'
// bounds. Throws std::runtime_error if the free space looks empty (no hit in 10000 n tries).
std::vector<common::Pose2> randomFreePoses(const FloorMap& map, int n, double clearance,
                                           uint32_t seed);

struct RandomWalkParams {
  double step_min = 0.2;     // m
  double step_max = 0.6;     // m
  double max_turn = 1.0;     // rad, largest heading change per step (uniform in +-max_turn)
  double clearance = 0.3;    // m, along every step
  int tries_per_step = 200;  // new directions tried before turning around
};

// Whether a step from `from` to `to` may be taken, beyond being free (e.g. it ends in a mapped
// area). Empty: every free step.
using StepAllowed = std::function<bool(const Eigen::Vector2d& from, const Eigen::Vector2d& to)>;

// `steps` poses after `start` (not included): each turns by a random angle, then moves a random
// distance straight through free space (and where `allowed` says so); heading = direction of
// the move. If no such move is found in tries_per_step attempts the robot turns on the spot by
// pi (a step of length 0).
std::vector<common::Pose2> randomWalk(const FloorMap& map, const common::Pose2& start, int steps,
                                      const RandomWalkParams& params, uint32_t seed,
                                      const StepAllowed& allowed = {});

}  // namespace tether::planner
