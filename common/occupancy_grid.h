#pragma once
// A 2-D occupancy grid of the floor in the world frame, with the conventions of the ROS map
// server (so that maps from any 2-D SLAM tool carry over): cell (i, j) covers
// [origin.x + i res, origin.x + (i+1) res) x [origin.y + j res, origin.y + (j+1) res), row
// j = 0 is the lowest y, and a cell holds kUnknown or its occupancy probability in percent.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace tether::common {

struct OccupancyGrid {
  static constexpr int8_t kUnknown = -1;
  static constexpr int8_t kFree = 0;
  static constexpr int8_t kOccupied = 100;
  // Classification of a cell's percentage (the map server's default thresholds, rounded).
  static constexpr int kFreeAtMost = 20;
  static constexpr int kOccupiedFrom = 65;

  double resolution = 0.05;                          // m per cell
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // m, the lower-left corner of cell (0, 0)
  int width = 0, height = 0;                         // cells
  std::vector<int8_t> cells;                         // width * height, row-major from row 0

  OccupancyGrid() = default;
  // All cells `fill`. Throws std::invalid_argument on a non-positive size or resolution.
  OccupancyGrid(int width, int height, double resolution, const Eigen::Vector2d& origin,
                int8_t fill = kUnknown);

  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < width && j < height; }
  int8_t at(int i, int j) const { return cells[static_cast<std::size_t>(j) * width + i]; }
  int8_t& at(int i, int j) { return cells[static_cast<std::size_t>(j) * width + i]; }
  // The cell holding world point p (may lie outside the grid: check inside()).
  void cellOf(const Eigen::Vector2d& p, int& i, int& j) const;
  Eigen::Vector2d center(int i, int j) const;

  bool freeCell(int i, int j) const;      // known and free; false outside the grid
  bool occupiedCell(int i, int j) const;  // known and occupied; false outside the grid
  // Neither free nor occupied (unknown, in between, or outside the grid).
  bool unknownCell(int i, int j) const { return !freeCell(i, j) && !occupiedCell(i, j); }
  bool freeAt(const Eigen::Vector2d& p) const;
  // This grid with its unknown cells free where `prior` (any geometry) saw them free: floor
  // seen free before that something now hides from the sensor.
  OccupancyGrid withPriorFree(const OccupancyGrid& prior) const;
  bool occupiedAt(const Eigen::Vector2d& p) const;

  int freeCount() const;
  double cellArea() const { return resolution * resolution; }
  // World-frame bounds (min corner, max corner).
  Eigen::Vector2d minCorner() const { return origin; }
  Eigen::Vector2d maxCorner() const { return origin + resolution * Eigen::Vector2d(width, height); }
  // The smallest sub-grid holding every known (non-unknown) cell, with `margin` cells around
  // it (clipped to the grid); an all-unknown grid gives itself.
  OccupancyGrid croppedToKnown(int margin = 1) const;
};

}  // namespace tether::common
