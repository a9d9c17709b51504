#include "common/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tether::common {

OccupancyGrid::OccupancyGrid(int w, int h, double res, const Eigen::Vector2d& o, int8_t fill)
    : resolution(res), origin(o), width(w), height(h) {
  if (w <= 0 || h <= 0 || !(res > 0.0)) {
    throw std::invalid_argument("occupancy grid: size " + std::to_string(w) + " x " +
                                std::to_string(h) + " at resolution " + std::to_string(res) +
                                " m: expected positive values");
  }
  cells.assign(static_cast<std::size_t>(w) * h, fill);
}

void OccupancyGrid::cellOf(const Eigen::Vector2d& p, int& i, int& j) const {
  i = static_cast<int>(std::floor((p.x() - origin.x()) / resolution));
  j = static_cast<int>(std::floor((p.y() - origin.y()) / resolution));
}

Eigen::Vector2d OccupancyGrid::center(int i, int j) const {
  return origin + resolution * Eigen::Vector2d(i + 0.5, j + 0.5);
}

bool OccupancyGrid::freeCell(int i, int j) const {
  if (!inside(i, j)) return false;
  const int v = at(i, j);
  return v >= 0 && v <= kFreeAtMost;
}

bool OccupancyGrid::occupiedCell(int i, int j) const {
  return inside(i, j) && at(i, j) >= kOccupiedFrom;
}

bool OccupancyGrid::freeAt(const Eigen::Vector2d& p) const {
  int i = 0, j = 0;
  cellOf(p, i, j);
  return freeCell(i, j);
}

bool OccupancyGrid::occupiedAt(const Eigen::Vector2d& p) const {
  int i = 0, j = 0;
  cellOf(p, i, j);
  return occupiedCell(i, j);
}

int OccupancyGrid::freeCount() const {
  int n = 0;
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) n += freeCell(i, j);
  return n;
}

OccupancyGrid OccupancyGrid::croppedToKnown(int margin) const {
  int i0 = width, j0 = height, i1 = -1, j1 = -1;
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) {
      if (at(i, j) == kUnknown) continue;
      i0 = std::min(i0, i);
      j0 = std::min(j0, j);
      i1 = std::max(i1, i);
      j1 = std::max(j1, j);
    }
  }
  if (i1 < 0) return *this;
  i0 = std::max(0, i0 - margin);
  j0 = std::max(0, j0 - margin);
  i1 = std::min(width - 1, i1 + margin);
  j1 = std::min(height - 1, j1 + margin);
  OccupancyGrid out(i1 - i0 + 1, j1 - j0 + 1, resolution,
                    origin + resolution * Eigen::Vector2d(i0, j0));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) out.at(i - i0, j - j0) = at(i, j);
  return out;
}

OccupancyGrid OccupancyGrid::withPriorFree(const OccupancyGrid& prior) const {
  OccupancyGrid out = *this;
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) {
      if (unknownCell(i, j) && prior.freeAt(center(i, j))) out.at(i, j) = kFree;
    }
  }
  return out;
}

}  // namespace tether::common
