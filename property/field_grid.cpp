#include "property/field_grid.h"

#include <cmath>
#include <stdexcept>

namespace tether::property {

bool FieldGrid::cellAt(const Eigen::Vector2d& p, int& ix, int& iy) const {
  const Eigen::Vector2d c = (p - origin) / resolution;
  ix = static_cast<int>(std::floor(c.x()));
  iy = static_cast<int>(std::floor(c.y()));
  return ix >= 0 && iy >= 0 && ix < width() && iy < height();
}

FieldGrid predictGrid(const GpField& gp, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                      double resolution) {
  if (!(resolution > 0) || !(hi.x() > lo.x()) || !(hi.y() > lo.y())) {
    throw std::invalid_argument("field grid: empty area or resolution not positive");
  }
  FieldGrid g;
  g.origin = lo;
  g.resolution = resolution;
  const int w = static_cast<int>(std::ceil((hi.x() - lo.x()) / resolution));
  const int h = static_cast<int>(std::ceil((hi.y() - lo.y()) / resolution));
  if (static_cast<long>(w) * h > 4000L * 4000L) {
    throw std::invalid_argument("field grid: more than 4000 x 4000 cells");
  }
  g.mean.resize(h, w);
  g.sd.resize(h, w);
  for (int iy = 0; iy < h; ++iy) {
    for (int ix = 0; ix < w; ++ix) {
      const GpPrediction p = gp.predict(g.cellCentre(ix, iy));
      g.mean(iy, ix) = p.mean;
      g.sd(iy, ix) = p.sd;
    }
  }
  return g;
}

}  // namespace tether::property
