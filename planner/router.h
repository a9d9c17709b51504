#pragma once
// Ways between two points of one leg: kept in the tracker's view of the leg's station where the
// free space allows (losing the tracker mid-way stops the explorer), merely free otherwise. A
// blocked straight move becomes via-points along an 8-connected A* path over a grid of the free
// space, shortcut by straight moves.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

#include "common/pose2.h"
#include "planner/coverage_plan.h"
#include "planner/floor_map.h"

namespace tether::planner {

using PointTest = std::function<bool(const Eigen::Vector2d&)>;

// The resolution of the routing grids for these parameters.
double routingResolution(const CoverageParams& p);

class Router {
 public:
  // `free_here`: where the way may go (besides being free in `map`).
  Router(const FloorMap& map, const common::Pose2& station, const CoverageParams& p,
         const PointTest& free_here);
  Router(const Router&) = delete;
  Router& operator=(const Router&) = delete;

  bool freeMove(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  bool trackedMove(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // Whether a point can be reached from `a` over the free floor (a grid of 5 cm).
  PointTest reachableFrom(const Eigen::Vector2d& a) const;
  // Via-points from a to b (excluding both); nullopt when no free way exists.
  std::optional<std::vector<Eigen::Vector2d>> way(const Eigen::Vector2d& a,
                                                  const Eigen::Vector2d& b) const;
  // The way from where the explorer stands (a) to b. Its own target hides the floor around it
  // from the laser, so `a` itself may lie within the clearance of unknown floor, where way()
  // finds none: then the first move goes straight over floor seen free to the nearest free
  // point within a metre (as reachableFrom seeds), from which way() goes on.
  std::optional<std::vector<Eigen::Vector2d>> wayFromStand(const Eigen::Vector2d& a,
                                                           const Eigen::Vector2d& b) const;

 private:
  struct Grid;
  bool visible(const Eigen::Vector2d& q) const;
  // A straight move from a to b over floor seen free (line of sight, every grid sample free).
  bool seenFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  const FloorMap& map_;
  common::Pose2 station_;
  CoverageParams p_;
  PointTest free_here_;
  std::shared_ptr<const Grid> free_, tracked_;
};

}  // namespace tether::planner
