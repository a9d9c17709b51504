#pragma once
// The odometry-only baseline at test positions: the explorer visits the positions in the order
// they were drawn (turn towards the next one, drive straight, turn to its viewing direction) and
// knows only its wheel odometry (sim::OdometryModel: the world's systematic and random encoder
// errors), started at the first position's reference pose. The obstacles between positions
// are ignored: odometry error depends on the wheel motion only.

#include <cstdint>
#include <vector>

#include "common/pose2.h"
#include "sim/world.h"

namespace tether::experiments {

// Odometry estimates (world frame) at each of `truth` (the first equals `start`).
std::vector<common::Pose2> odometryTour(const std::vector<common::Pose2>& truth,
                                        const common::Pose2& start, const sim::RobotSpec& robot,
                                        uint64_t seed);

}  // namespace tether::experiments
