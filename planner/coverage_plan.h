#pragma once
// Seed-spreader coverage plans (paper 1.4, 1.6): for each room, in mapping order, one leg with
// the room's base station and waypoints on parallel lanes.
//
// Per room: free space = inside the room polygon, outside obstacles, at least `clearance` from
// every blocking segment. Lanes run along the room's longer side at spacing <= d, spread evenly
// over the free extent; along a lane the free intervals get waypoints spaced <= d, spread evenly
// (so each waypoint owns a cell of at most d x d: every free point of the lane band is within
// d/2 of a waypoint along both axes). Lanes are visited boustrophedon (alternating direction).
// A fill pass adds a waypoint wherever a free, visible sample is still farther than d/2 (in
// either axis) from every capture waypoint (obstacles can cut a lane band). Where the straight
// move between consecutive waypoints is blocked, via-points (no capture headings) are inserted
// along a grid path. Capture waypoints must be visible from the leg's base station: within
// [min_range, tracker_range] and in line of sight; the others are dropped and reported.
// Capture headings: 1 = the direction of travel, 4 = the world headings 0, pi/2, pi, -pi/2.
//
// The base's body (base_radius > 0) is kept clear of like an obstacle on each leg. Between legs
// the explorer moves ahead into the next room before the base relocates: the last via-point of
// a leg is a transfer point in the next room, visible from both stations, out of the way of the
// base's straight drive between them (a base standing in a doorway would block the explorer's
// way through it). Reaching it is tracked from the old station; the next leg starts there.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "planner/floor_map.h"

namespace tether::planner {

struct CoverageParams {
  double spacing = 0.4;         // m, lane spacing d and waypoint spacing along a lane
  int headings = 1;             // 1 (forward) or 4 (orthogonal world headings)
  double clearance = 0.3;       // m, robot radius plus a margin
  double tracker_range = 12.0;  // m, farthest a waypoint may be from its base station
  double min_range = 0.6;       // m, nearest (the base's own body and the tracker's minimum)
  // The base standing at a leg's station is a disc of this radius the explorer keeps `clearance`
  // away from while that leg is mapped (it does not block the tracker's sight). 0: ignored.
  double base_radius = 0.0;  // m
  // Sight lines passing this far either side of a waypoint must be clear too (the tracked
  // target's half-width: grazing an obstacle hides part of it). 0: the centre only.
  double sight_margin = 0.0;  // m
  // Where the explorer stands when the plan starts: the first leg begins with the way from
  // there to its first waypoint, around the base and obstacles (a straight drive may run into
  // the base). Empty: the explorer starts at the first waypoint.
  std::optional<Eigen::Vector2d> explorer_start;
};

struct Waypoint {
  int id = 0;  // plan-wide, in execution order
  int leg = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::vector<double> headings;  // rad, world; empty: a via-point (pass through, no capture)
  bool isCapture() const { return !headings.empty(); }
};

struct Leg {
  std::string room;
  common::Pose2 base_station;
  std::vector<Waypoint> waypoints;  // execution order
};

struct DroppedWaypoint {
  int leg = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::string reason;  // "out_of_range", "too_close", "occluded", "unreachable"
};

struct Plan {
  std::string world;
  double spacing = 0.0;
  int headings = 1;
  std::vector<Leg> legs;
  std::vector<DroppedWaypoint> dropped;

  int numWaypoints() const;  // all, via-points included
  int numCaptureWaypoints() const;
  int numCaptures() const;    // sum of headings
  double pathLength() const;  // m, along the waypoints of every leg (not between legs)
};

// Why `p` is not visible from `station` ("" if it is).
std::string visibilityProblem(const FloorMap& map, const common::Pose2& station,
                              const Eigen::Vector2d& p, const CoverageParams& params);

// One leg to plan on its own (the explorer plans each leg when the base stands at its station
// and has mapped the floor from there).
struct LegSpec {
  int index = 0;  // leg number (waypoints carry it)
  std::string name;
  common::Pose2 base_station;
  Polygon area;  // the part of the floor to cover; empty: all of the map
  // Points already covered (by earlier legs): not planned again. Empty: none.
  std::function<bool(const Eigen::Vector2d&)> excluded;
  // Where the explorer stands when the leg starts: the leg begins with the way from there to
  // its first waypoint, around the base and obstacles. Empty: at the first waypoint.
  std::optional<Eigen::Vector2d> start;
  int first_id = 0;  // waypoint ids count from here
};

// The leg's seed-spreader waypoints (see the top of this file). Dropped waypoints are appended
// to `dropped`. Throws std::invalid_argument on bad parameters.
Leg planLeg(const FloorMap& map, const LegSpec& spec, const CoverageParams& params,
            std::vector<DroppedWaypoint>* dropped);

// The way from `start` (the explorer, tracked from station `from`) to a transfer point T from
// which the base at `to` will track it: T lies in `to_area` (empty: beyond `to` as seen from
// `from`, where the floor still to map is), is free and visible from both stations, and is out
// of the base's straight drive from one to the other.
// Returns the via-points with T last, or nullopt when there is no such point or way.
std::optional<std::vector<Eigen::Vector2d>> planTransfer(
    const FloorMap& map, const common::Pose2& from, const common::Pose2& to, const Polygon& to_area,
    const Eigen::Vector2d& start, const CoverageParams& params);

// Every room of the map in order (a point belongs to the first room containing it), with the
// transfers between them. Throws std::invalid_argument on bad parameters (spacing <= 0,
// headings not 1 or 4, ...).
Plan planCoverage(const FloorMap& map, const CoverageParams& params);

}  // namespace tether::planner
