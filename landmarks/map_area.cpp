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
  std::vector<double> nearest;
  for (size_t i = 0; i < positions_.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < positions_.size(); ++j) {
      if (j != i) best = std::min(best, (positions_[j] - positions_[i]).norm());
    }
    if (std::isfinite(best)) nearest.push_back(best);
  }
  if (!nearest.empty()) {
    std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
    spacing_ = nearest[nearest.size() / 2];
  }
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
