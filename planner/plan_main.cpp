// tether-plan: a seed-spreader coverage plan for a world, as JSON and drawn on its map (PNG).
#include <CLI/CLI.hpp>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "planner/coverage_plan.h"
#include "planner/plan_json.h"
#include "planner/world_floor_map.h"
#include "sim/world.h"

int main(int argc, char** argv) {
  using namespace tether;
  CLI::App app{
      "tether-plan: seed-spreader coverage plan (legs of base station + waypoints) "
      "for a world; writes the plan as JSON and a PNG of it on the top-down map"};
  std::string world_name, out = "plan.json", png;
  double spacing = 0.4, clearance = 0, range = 0, min_range = 0, base_radius = 0;
  int headings = 1;
  app.add_option("--world", world_name, "World name (sim/worlds) or YAML path")->required();
  app.add_option("--spacing", spacing, "m, lane and waypoint spacing d (paper: 0.40, 0.25)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--headings", headings, "capture headings per waypoint: 1 (forward) or 4")
      ->check(CLI::IsMember({1, 4}))
      ->capture_default_str();
  // Defaults are what tether-explorer plans with for the world's robots.
  auto* o_clear =
      app.add_option("--clearance", clearance,
                     "m, minimum distance to walls and obstacles (default: explorer radius + 0.1)")
          ->check(CLI::NonNegativeNumber);
  auto* o_range = app.add_option("--range", range,
                                 "m, tracker range from the base station (default: the laser's)")
                      ->check(CLI::PositiveNumber);
  auto* o_min = app.add_option("--min-range", min_range,
                               "m, nearest a waypoint may be to the base station (default 0.6)")
                    ->check(CLI::NonNegativeNumber);
  auto* o_base =
      app.add_option(
             "--base-radius", base_radius,
             "m, the base's body the explorer keeps clear of (default: the world's; 0: ignore)")
          ->check(CLI::NonNegativeNumber);
  app.add_option("--out", out, "Plan JSON file (the PNG goes next to it unless --png)")
      ->capture_default_str();
  app.add_option("--png", png, "PNG file of the plan on the map");
  CLI11_PARSE(app, argc, argv);
  try {
    const sim::World world = sim::loadWorld(world_name);
    planner::CoverageParams p = planner::coverageParamsFor(world, spacing, headings);
    if (*o_clear) p.clearance = clearance;
    if (*o_range) p.tracker_range = range;
    if (*o_min) p.min_range = min_range;
    if (*o_base) p.base_radius = base_radius;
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
