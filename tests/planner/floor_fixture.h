#pragma once
// A two-room floor for planner tests: rooms [0,4]x[0,4] and [4,8]x[0,4], a divider at x = 4
// with a doorway y in [1.5, 2.5], a box in each room.

#include "planner/floor_map.h"

namespace tether::testing {

inline planner::Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

inline planner::FloorMap twoRooms() {
  planner::FloorMap m;
  m.name = "fixture";
  m.rooms.push_back({"room1", rect(0, 0, 4, 4), common::Pose2(2.0, 2.0, 0.0)});
  m.rooms.push_back({"room2", rect(4, 0, 8, 4), common::Pose2(4.1, 2.0, 0.0)});
  const planner::Polygon outer = rect(0, 0, 8, 4);
  for (size_t i = 0; i < outer.size(); ++i) m.blocking.push_back({outer[i], outer[(i + 1) % 4]});
  m.blocking.push_back({{4, 0}, {4, 1.5}});
  m.blocking.push_back({{4, 2.5}, {4, 4}});
  m.obstacles.push_back(rect(0.1, 3.15, 0.9, 3.65));
  m.obstacles.push_back(rect(6.0, 1.2, 6.6, 2.6));  // hides part of room 2 from its station
  for (const auto& o : m.obstacles) {
    for (size_t i = 0; i < o.size(); ++i) m.blocking.push_back({o[i], o[(i + 1) % o.size()]});
  }
  return m;
}

}  // namespace tether::testing
