#include "planner/world_floor_map.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/target_geometry.h"
#include "sim/top_down_map.h"

namespace tether::planner {

FloorMap floorMapFromWorld(const sim::World& world) {
  FloorMap m;
  m.name = world.name;
  for (const auto& r : world.rooms) m.rooms.push_back({r.name, r.polygon, r.base_station});
  for (const auto& [a, b] : world.blockingSegments()) m.blocking.push_back({a, b});
  for (const auto& b : world.boxes) m.obstacles.push_back(b.corners());
  return m;
}

CoverageParams coverageParamsFor(const sim::World& world, double spacing, int headings) {
  CoverageParams p;
  p.spacing = spacing;
  p.headings = headings;
  p.tracker_range = world.laser.range_max;
  p.base_radius = world.base.radius;
  p.sight_margin = common::ThreePlaneTarget{}.fin_length;
  p.clearance = std::max(p.clearance, world.explorer.radius + 0.1);
  p.explorer_start = world.explorer_start.translation();
  return p;
}

cv::Mat drawPlan(const sim::World& world, const Plan& plan, double px_per_m) {
  const sim::MapTransform t = sim::mapTransformFor(world, px_per_m);
  cv::Mat img = sim::drawTopDownMap(world, t);
  const cv::Scalar colors[] = {{200, 90, 0}, {0, 140, 0}, {160, 0, 160}, {0, 120, 200}};
  const int r = std::max(2, static_cast<int>(px_per_m * 0.03));
  for (size_t k = 0; k < plan.legs.size(); ++k) {
    const auto& leg = plan.legs[k];
    const cv::Scalar c = colors[k % 4];
    for (size_t m = 1; m < leg.waypoints.size(); ++m) {
      cv::line(img, t.point(leg.waypoints[m - 1].position), t.point(leg.waypoints[m].position), c,
               1, cv::LINE_AA);
    }
    for (const auto& w : leg.waypoints) {
      if (!w.isCapture()) {
        cv::circle(img, t.point(w.position), r, c, 1, cv::LINE_AA);
        continue;
      }
      cv::circle(img, t.point(w.position), r, c, cv::FILLED, cv::LINE_AA);
      for (double h : w.headings) {
        const Eigen::Vector2d tip = w.position + 0.08 * Eigen::Vector2d(std::cos(h), std::sin(h));
        cv::line(img, t.point(w.position), t.point(tip), c, 1, cv::LINE_AA);
      }
    }
    sim::drawPose(img, t, leg.base_station, 0.2, c, 2);
  }
  for (const auto& d : plan.dropped) {
    const cv::Point p = t.point(d.position);
    cv::line(img, p + cv::Point(-r, -r), p + cv::Point(r, r), {0, 0, 220}, 1, cv::LINE_AA);
    cv::line(img, p + cv::Point(-r, r), p + cv::Point(r, -r), {0, 0, 220}, 1, cv::LINE_AA);
  }
  return img;
}

}  // namespace tether::planner
