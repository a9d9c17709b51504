#pragma once
// A plain floor description for planning (independent of the simulator's World): rooms in
// mapping order with their base stations, the segments that block motion and line of sight
// (walls and obstacle edges), obstacle footprints, and optionally an occupancy grid (the base's
// own laser map, or a floor plan file). Where a grid is given, only its free cells are free and
// its occupied cells block sight; with no rooms, the grid alone says where the floor is.
// Metres, world frame.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "planner/grid_floor.h"

namespace tether::planner {

using Polygon = std::vector<Eigen::Vector2d>;  // counter-clockwise, not closed

struct Segment {
  Eigen::Vector2d a, b;
};

struct Room {
  std::string name;
  Polygon polygon;             // free floor of the room
  common::Pose2 base_station;  // where the base stands while this room is mapped
};

// A disc the explorer must keep out of without it blocking line of sight: the base robot
// standing at its station.
struct KeepOut {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;  // m
};

struct FloorMap {
  std::string name;
  std::vector<Room> rooms;                // in mapping order
  std::vector<Segment> blocking;          // walls and obstacle edges
  std::vector<Polygon> obstacles;         // footprints (their edges should also be in `blocking`)
  std::vector<KeepOut> keep_out;          // no motion within radius + clearance; sight unaffected
  std::shared_ptr<const GridFloor> grid;  // optional

  // Index of the first room containing p, or -1.
  int roomAt(const Eigen::Vector2d& p) const;
  bool insideObstacle(const Eigen::Vector2d& p) const;
  // Distance from p to the nearest blocking segment or obstacle edge.
  double clearance(const Eigen::Vector2d& p) const;
  // In a room (when there are rooms), outside every obstacle, on a free grid cell (when there
  // is a grid), at least `min_clearance` from everything blocking, from every cell of the grid
  // that is not free, and from every keep-out disc.
  bool isFree(const Eigen::Vector2d& p, double min_clearance) const;
  // True when the open segment a-b crosses no blocking segment or obstacle edge.
  bool lineOfSight(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // A robot of clearance radius can move straight from a to b (checked every clearance/4).
  bool segmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double min_clearance) const;
  // Axis-aligned bounds of the rooms (min, max); with no rooms, of the grid.
  std::pair<Eigen::Vector2d, Eigen::Vector2d> bounds() const;
};

bool pointInPolygon(const Eigen::Vector2d& p, const Polygon& poly);
double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b);
// Proper or touching intersection of the closed segments p1-p2 and q1-q2.
bool segmentsIntersect(const Eigen::Vector2d& p1, const Eigen::Vector2d& p2,
                       const Eigen::Vector2d& q1, const Eigen::Vector2d& q2);

}  // namespace tether::planner
