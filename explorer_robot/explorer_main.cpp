// tether-explorer: the exploring robot.
// Mapping mode (default): follows the seed-spreader plan on its fused pose (EKF: odometry
// prediction, tracker updates), stops at each waypoint for a fresh tracker fix, turns to each
// capture heading, asks the camera for an image and records it (CAPTURE on LCM and the session
// directory). Each leg is planned on the floor the base's laser mapped from its station
// (FLOOR_MAP), or on a floor plan file. Restarted on the same session directory it resumes
// without taking captures again (explorer_robot/mapping_node.h, mapping_process.cpp).
// Single-robot mode (--single-robot): no base, no tracker. Drives a seeded random walk on its
// EKF (odometry prediction) and fuses the VISUAL_FIX of an image taken at each step's end
// (explorer_robot/localization_walk.h, single_robot_process.cpp).
#include <CLI/CLI.hpp>
#include <iostream>
#include <vector>

#include "common/angle.h"
#include "common/number_list.h"
#include "common/shutdown_signal.h"
#include "explorer_robot/explorer_processes.h"

using namespace tether::explorer_robot;

namespace {

tether::common::Pose2 parseStart(const std::string& text, const std::string& option = "--start") {
  const auto v = tether::common::parseNumberList(text, 3, option);
  return {v[0], v[1], tether::common::deg2rad(v[2])};
}

// The options of the mapping mode only.
std::vector<CLI::Option*> addMappingOptions(CLI::App& app, MappingOptions& mo,
                                            std::string& odometry_start_text) {
  auto* spacing = app.add_option("--spacing", mo.spacing, "Mapping: seed-spreader spacing, m")
                      ->check(CLI::Range(0.05, 5.0))
                      ->capture_default_str();
  auto* headings =
      app.add_option("--headings", mo.headings, "Mapping: capture headings per waypoint: 1 or 4")
          ->check(CLI::IsMember({1, 4}))
          ->capture_default_str();
  auto* range = app.add_option("--tracker-range", mo.tracker_range,
                               "Mapping: m, the base laser's range (waypoints beyond are dropped)")
                    ->check(CLI::Range(0.5, 100.0))
                    ->capture_default_str();
  auto* base = app.add_option("--base-radius", mo.base_radius,
                              "Mapping: m, the base's body radius, kept clear of")
                   ->check(CLI::Range(0.0, 5.0))
                   ->capture_default_str();
  auto* clearance = app.add_option("--clearance", mo.clearance,
                                   "Mapping: m from obstacles and unknown floor (the explorer's "
                                   "radius and a margin)")
                        ->check(CLI::Range(0.0, 5.0))
                        ->capture_default_str();
  auto* reserve = app.add_option("--reserve-mb", mo.reserve_mb,
                                 "Mapping: MB kept free on the disk of --out; when a capture "
                                 "would leave less, the explorer stops (exit code 3) with its "
                                 "captures kept, to resume once there is room")
                      ->check(CLI::Range(0.0, 1e9))
                      ->capture_default_str();
  auto* odometry_start =
      app.add_option("--odometry-start", odometry_start_text,
                     "Mapping: X,Y,THETA_DEG where the odometry-only estimate goes on from (a "
                     "resumed session's, from its log; default --start)");
  return {spacing, headings, range, base, clearance, reserve, odometry_start};
}

// The options of the single-robot mode only.
std::vector<CLI::Option*> addSingleRobotOptions(CLI::App& app, SingleRobotOptions& so) {
  return {app.add_option("--walk-steps", so.walk_steps, "Single-robot: random-walk steps")
              ->check(CLI::Range(1, 10000))
              ->capture_default_str(),
          app.add_option("--seed", so.seed, "Single-robot: seed of the random walk")
              ->capture_default_str(),
          app.add_option("--start-sigma", so.start_sigma_text,
                         "Single-robot: start standard deviations s_xy,s_theta (m, rad)")
              ->capture_default_str(),
          app.add_option("--view-headings", so.view_headings_text,
                         "Single-robot: viewing directions the map knows, degrees, comma-separated")
              ->capture_default_str(),
          app.add_option("--map", so.map_file,
                         "Single-robot: the learned map; at each stop the robot then turns to the "
                         "view heading in which the map has the most landmarks from its estimate "
                         "(ties: the nearest to the step's direction)")
              ->check(CLI::ExistingFile),
          app.add_option("--walk-area", so.walk_area_file,
                         "Single-robot: a learned map; every step of the walk ends within one "
                         "training spacing of a position whose images gave its landmarks (default: "
                         "anywhere on the free floor)")
              ->check(CLI::ExistingFile),
          app.add_option("--max-views", so.max_views,
                         "Single-robot: viewing directions tried at one stop while the localizer "
                         "rejects the view (1: one view per stop, as the paper's walk)")
              ->check(CLI::Range(1, 16))
              ->capture_default_str(),
          app.add_option("--fix-timeout", so.fix_timeout_s,
                         "Single-robot: s of message time to wait for an image's VISUAL_FIX")
              ->check(CLI::Range(0.1, 600.0))
              ->capture_default_str()};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-explorer: the exploring robot.\n"
      "Mapping mode (default): the explorer of a two-robot mapping session. At each station of "
      "the base it plans a seed-spreader leg at --spacing over the floor the base's laser "
      "mapped (FLOOR_MAP; or over --floor-plan) and in the tracker's view, follows it on its EKF "
      "(odometry + the base's TRACKER fixes) and records a CAPTURE at each waypoint and capture "
      "heading into --out/captures; between legs it moves where both stations see it and asks "
      "the base to move (RELOCATION). The floor it last planned on is written to "
      "--out/floor_map.yaml.\n"
      "Single-robot mode (--single-robot): no base, no tracker. The EKF starts at --start with "
      "the covariance of --start-sigma; the robot drives a random walk of --walk-steps steps "
      "(--seed) on its estimate over the free floor of --floor-plan (with --walk-area MAP, "
      "every step ends where MAP was learned). At each step's end it turns to the nearest of "
      "--view-headings (with --map: the one the map sees most from there), stops, asks for an "
      "image (CAMERA_REQUEST) and waits up to --fix-timeout s of message time for the "
      "VISUAL_FIX of that image (from tether-localize --lcm); an accepted fix that passes the "
      "EKF's Mahalanobis gate is fused with the odometry; a view the localizer rejects makes "
      "the robot turn to another of the view headings and look again (up to --max-views views "
      "at one stop). Publishes EXPLORER_POSE (with the odometry-only pose) and STATUS (state "
      "\"done\" at the end), and writes one line per stop to --out/localization_walk.csv."};
  std::string out_dir, lcm_url, prefix, auth_key, start_text, floor_plan;
  bool single_robot = false;
  MappingOptions mo;
  SingleRobotOptions so;
  app.add_option("--start", start_text,
                 "the robot's world pose at start: X,Y,THETA_DEG (the operator's; the mapping "
                 "filter then starts from the first tracker fix)")
      ->required();
  app.add_option("--floor-plan", floor_plan,
                 "map-server floor plan (YAML + PGM/PNG, as 2-D SLAM tools write them). Mapping: "
                 "plan on it instead of the base's FLOOR_MAP. Single-robot: required, the free "
                 "floor of the walk")
      ->check(CLI::ExistingFile);
  std::string odometry_start_text;
  const std::vector<CLI::Option*> mapping_only = addMappingOptions(app, mo, odometry_start_text);
  app.add_option("--out", out_dir,
                 "Mapping: session directory (captures in OUT/captures). Single-robot: directory "
                 "of localization_walk.csv (replaced)")
      ->required();
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--prefix", prefix, "Channel name prefix");
  app.add_option("--auth-key", auth_key,
                 "Key file authenticating the command channels (default: $TETHER_AUTH_KEY)");
  auto* f_single = app.add_flag("--single-robot", single_robot,
                                "Single-robot localization walk (see above) instead of mapping");
  const std::vector<CLI::Option*> single_only = addSingleRobotOptions(app, so);
  for (CLI::Option* opt : single_only) opt->needs(f_single);
  for (CLI::Option* opt : mapping_only) f_single->excludes(opt);
  CLI11_PARSE(app, argc, argv);

  tether::common::installShutdownHandlers();
  try {
    const tether::common::Pose2 start = parseStart(start_text);
    if (single_robot) {
      if (floor_plan.empty())
        throw std::invalid_argument("--single-robot needs --floor-plan FILE.yaml (the free floor)");
      so.start = start;
      so.floor_plan = floor_plan;
      so.out_dir = out_dir;
      so.lcm_url = lcm_url;
      so.auth_key = auth_key;
      so.prefix = prefix;
      runSingleRobot(so);
    } else {
      mo.start = start;
      if (!odometry_start_text.empty())
        mo.odometry_start = parseStart(odometry_start_text, "--odometry-start");
      mo.floor_plan = floor_plan;
      mo.out_dir = out_dir;
      mo.lcm_url = lcm_url;
      mo.auth_key = auth_key;
      mo.prefix = prefix;
      return runMapping(mo);
    }
  } catch (const std::exception& e) {
    std::cerr << "tether-explorer: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
