// tether-plan: a seed-spreader coverage plan for a world, as JSON and drawn on its map (PNG).
#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include <iostream>

#include "planner/coverage_plan.h"
#include "planner/plan_json.h"
#include "planner/world_floor_map.h"
#include "sim/world.h"

int main(int argc, char** argv) {
  using namespace tether;
  CLI::App app{"tether-plan: seed-spreader coverage plan (legs of base station + waypoints) "
               "for a world; writes the plan as JSON and a PNG of it on the top-down map"};
  std::string world_name, out = "plan.json", png;
  planner::CoverageParams p;
  app.add_option("--world", world_name, "World name (sim/worlds) or YAML path")->required();
  app.add_option("--spacing", p.spacing, "m, lane and waypoint spacing d (paper: 0.40, 0.25)")
      ->check(CLI::PositiveNumber);
  app.add_option("--headings", p.headings, "capture headings per waypoint: 1 (forward) or 4")
      ->check(CLI::IsMember({1, 4}));
  app.add_option("--clearance", p.clearance, "m, minimum distance to walls and obstacles");
  app.add_option("--range", p.tracker_range, "m, tracker range from the base station");
  app.add_option("--min-range", p.min_range, "m, nearest a waypoint may be to the base station");
  app.add_option("--out", out, "Plan JSON file (the PNG goes next to it unless --png)");
  app.add_option("--png", png, "PNG file of the plan on the map");
  CLI11_PARSE(app, argc, argv);
  try {
    const sim::World world = sim::loadWorld(world_name);
    const planner::Plan plan = planner::planCoverage(planner::floorMapFromWorld(world), p);
    planner::savePlan(plan, out);
    if (png.empty()) {
      png = out;
      const auto dot = png.rfind(".json");
      png = (dot != std::string::npos ? png.substr(0, dot) : png) + ".png";
    }
    if (!cv::imwrite(png, planner::drawPlan(world, plan))) {
      throw std::runtime_error(png + ": cannot write");
    }
    std::cout << "tether-plan: " << world.name << ": " << plan.legs.size() << " legs, "
              << plan.numCaptureWaypoints() << " capture waypoints (" << plan.numCaptures()
              << " captures), " << plan.numWaypoints() - plan.numCaptureWaypoints()
              << " via-points, " << plan.dropped.size() << " dropped as not visible, path "
              << plan.pathLength() << " m -> " << out << ", " << png << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tether-plan: " << e.what() << "\n";
    return 1;
  }
}
