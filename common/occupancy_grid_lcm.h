#pragma once
// The floor grid on FLOOR_MAP: common::OccupancyGrid <-> occupancy_grid_t, with the station the
// base mapped it from.

#include <cstdint>
#include <optional>
#include <string>

#include "common/occupancy_grid.h"
#include "common/pose2.h"
#include "tether/occupancy_grid_t.hpp"

namespace tether::common {

struct StationGrid {
  int64_t utime = 0;
  int station = 0;
  Pose2 station_pose;
  int64_t version = 0;
  OccupancyGrid grid;
};

tether::occupancy_grid_t toLcm(const StationGrid& g);
// What is malformed in the message, naming the field (sizes that disagree or exceed 4096 x 4096
// cells, a non-positive resolution, non-finite numbers, cell values outside -1..100), or nothing.
std::optional<std::string> stationGridError(const tether::occupancy_grid_t& m);
// Throws std::invalid_argument with stationGridError's text when the message is malformed.
StationGrid stationGridFromLcm(const tether::occupancy_grid_t& m);

}  // namespace tether::common
