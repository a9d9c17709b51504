#include "common/occupancy_grid_lcm.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/lcm_convert.h"

namespace tether::common {

tether::occupancy_grid_t toLcm(const StationGrid& g) {
  tether::occupancy_grid_t m{};
  m.utime = g.utime;
  m.station = g.station;
  m.station_pose = toLcm(g.station_pose);
  m.version = g.version;
  m.resolution = g.grid.resolution;
  m.origin_x = g.grid.origin.x();
  m.origin_y = g.grid.origin.y();
  m.width = g.grid.width;
  m.height = g.grid.height;
  m.num_cells = static_cast<int32_t>(g.grid.cells.size());
  m.cells = g.grid.cells;
  return m;
}

std::optional<std::string> stationGridError(const tether::occupancy_grid_t& m) {
  auto bad = [](const std::string& what) { return "occupancy grid message: " + what; };
  constexpr int32_t kMaxSide = 4096;
  if (m.width <= 0 || m.height <= 0 || m.width > kMaxSide || m.height > kMaxSide)
    return bad("size " + std::to_string(m.width) + " x " + std::to_string(m.height));
  if (static_cast<int64_t>(m.width) * m.height != m.num_cells ||
      m.cells.size() != static_cast<std::size_t>(m.num_cells))
    return bad("num_cells " + std::to_string(m.num_cells) + " for " + std::to_string(m.width) +
               " x " + std::to_string(m.height));
  if (!(m.resolution > 0.0) || !std::isfinite(m.resolution) || !std::isfinite(m.origin_x) ||
      !std::isfinite(m.origin_y))
    return bad("resolution or origin not a finite positive number");
  if (!std::isfinite(m.station_pose.x) || !std::isfinite(m.station_pose.y) ||
      !std::isfinite(m.station_pose.theta) || m.station < 0)
    return bad("station " + std::to_string(m.station) + " or its pose");
  for (int8_t c : m.cells)
    if (c < -1 || c > 100) return bad("cell value " + std::to_string(c));
  return std::nullopt;
}

StationGrid stationGridFromLcm(const tether::occupancy_grid_t& m) {
  if (const auto e = stationGridError(m)) throw std::invalid_argument(*e);
  StationGrid g;
  g.utime = m.utime;
  g.station = m.station;
  g.station_pose = fromLcm(m.station_pose);
  g.version = m.version;
  g.grid = OccupancyGrid(m.width, m.height, m.resolution, {m.origin_x, m.origin_y});
  g.grid.cells = m.cells;
  return g;
}

}  // namespace tether::common
