#pragma once
// A mapped field on a regular grid: the GP's mean and standard deviation at each cell's centre.
// Cell (ix, iy) covers [origin + (ix, iy) * resolution, + resolution); iy counts up from the
// bottom (images are written top row first, the map-server way).

#include <Eigen/Core>
#include <string>

#include "property/gp_field.h"

namespace tether::property {

struct FieldGrid {
  std::string property, units;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  // m, lower-left corner of cell (0, 0)
  double resolution = 0.05;                          // m per cell
  Eigen::MatrixXd mean, sd;                          // (iy, ix)

  int width() const { return static_cast<int>(mean.cols()); }
  int height() const { return static_cast<int>(mean.rows()); }
  Eigen::Vector2d cellCentre(int ix, int iy) const {
    return origin + resolution * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }
  // The cell holding p; false outside the grid.
  bool cellAt(const Eigen::Vector2d& p, int& ix, int& iy) const;
};

// The grid covering [lo, hi] at `resolution`, predicted by `gp`.
FieldGrid predictGrid(const GpField& gp, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                      double resolution);

}  // namespace tether::property
