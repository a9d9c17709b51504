#include "landmarks/map_area.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tether::landmarks {

namespace {

// Positions closer than this are one (the groups' captures at one waypoint differ only by the
// tracker's noise).
constexpr double kSamePositionM = 0.01;

}  // namespace

double medianSpacing(const std::vector<Eigen::Vector2d>& positions) {
  std::vector<double> nearest;
  for (size_t i = 0; i < positions.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < positions.size(); ++j) {
      const double d = (positions[i] - positions[j]).norm();
      if (j != i && d > 1e-9) best = std::min(best, d);
    }
    if (std::isfinite(best)) nearest.push_back(best);
  }
  if (nearest.empty()) return 0.0;
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  return nearest[nearest.size() / 2];
}

MapArea::MapArea(const LandmarkMap& map) {
  for (const auto& group : map.headings) {
    for (const auto& lm : group.landmarks) {
      const Eigen::MatrixXd& c = lm.rbf.centres();
      for (Eigen::Index i = 0; i < c.rows(); ++i) {
        const Eigen::Vector2d p(c(i, 0), c(i, 1));
        if (positions_.empty() || distance(p) > kSamePositionM) positions_.push_back(p);
      }
    }
  }
  if (positions_.empty()) throw std::invalid_argument("MapArea: the map has no landmark");
  spacing_ = medianSpacing(positions_);
}

double MapArea::distance(const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& q : positions_) best = std::min(best, (q - p).squaredNorm());
  return std::sqrt(best);
}

bool MapArea::contains(const Eigen::Vector2d& p, double spacings) const {
  return distance(p) <= spacings * spacing_ + kSamePositionM;
}

}  // namespace tether::landmarks
