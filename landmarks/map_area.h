#pragma once
// Where a map was learned: the training positions whose images gave its landmarks. A robot
// walking to localize with the map (explorer_robot, single-robot mode) keeps its stops there;
// outside, e.g. in the tracker's shadow behind an obstacle, the map has no landmarks to match
// and a weak view can pass for another place.

#include <Eigen/Core>
#include <vector>

#include "landmarks/landmark_map.h"

namespace tether::landmarks {

// The median distance from a training position to its nearest other one (m; coincident ones do
// not count; 0 for fewer than two): the spacing the learner, the localizer and the map area
// measure their radii in.
double medianSpacing(const std::vector<Eigen::Vector2d>& positions);

class MapArea {
 public:
  // The distinct training positions of all groups' landmark models (their RBF centres) and
  // their spacing, the median distance from one to its nearest other. Throws
  // std::invalid_argument if the map has no landmark.
  explicit MapArea(const LandmarkMap& map);

  // Within `spacings` training spacings of a training position.
  bool contains(const Eigen::Vector2d& p, double spacings = 1.0) const;
  double distance(const Eigen::Vector2d& p) const;  // m, to the nearest training position

  const std::vector<Eigen::Vector2d>& positions() const { return positions_; }
  double spacing() const { return spacing_; }  // m

 private:
  std::vector<Eigen::Vector2d> positions_;
  double spacing_ = 0.0;
};

}  // namespace tether::landmarks
