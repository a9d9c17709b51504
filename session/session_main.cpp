// tether-session: one command from a world to a recorded, reported session.
// Mapping (default): starts lcm-logger, tether-sim, tether-base and tether-explorer on an LCM
// URL of its own and ends them cleanly when the plan is done (or on Ctrl-C, keeping what was
// captured). Single-robot localization (--single-robot --map MAP): lcm-logger,
// tether-localize --lcm, tether-sim and tether-explorer --single-robot, ended when the walk is
// done. Both show progress from STATUS, then write summary.json and plots into the session
// directory (session_launcher.h does the processes, the reports the rest).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "common/angle.h"
#include "common/lcm_node.h"
#include "landmarks/localizer_params_reader.h"
#include "occupancy/map_server_file.h"
#include "planner/site_file.h"
#include "session/capture_log_repair.h"
#include "session/localization_report.h"
#include "session/map_check.h"
#include "session/radio_link.h"
#include "session/session_launcher.h"
#include "session/session_report.h"
#include "session/walk_stops.h"
#include "sim/floor_plan_export.h"
#include "sim/sensor_profile.h"
#include "sim/world.h"

namespace fs = std::filesystem;
using tether::session::LaunchOptions;
using tether::session::SessionLauncher;

namespace {

// The localizer runs in wall time, the walk waits for a fix in message time: a fix may take this
// many wall seconds, whatever the simulation's speed.
constexpr double kFixWallSeconds = 5.0;

std::string writeReport(bool single_robot, const std::string& out_dir,
                        const tether::sim::World& world, const std::string& stop_reason,
                        const std::string& map_file,
                        const std::optional<tether::session::LiveProgress>& live = std::nullopt,
                        const nlohmann::json& extra = nlohmann::json::object()) {
  return single_robot
             ? tether::session::writeLocalizationReport(out_dir, world, stop_reason, map_file)
             : tether::session::writeSessionReport(out_dir, world, stop_reason, live, extra);
}

// A complete record: what the logger missed of the capture index goes into the log from the
// capture store (session/capture_log_repair.h). The summary says how much was missing.
nlohmann::json completeTheLog(const std::string& log_path, const std::string& out_dir) {
  const auto before = tether::session::completeCaptureLog(log_path, out_dir);
  if (before.missing > 0) {
    std::cerr << "tether-session: the log missed " << before.missing << " of " << before.captures
              << " captures; appended them from the capture store\n";
  }
  return {{"captures_missing_from_log_before_repair", before.missing},
          {"captures_appended_to_log", before.missing}};
}

// A robot's start pose as its --start option: X,Y,THETA_DEG.
// "a,b" -> {"a", "b"} (empty: none).
std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

std::string startArg(const tether::common::Pose2& p) {
  std::ostringstream o;
  o.precision(10);
  o << p.x << "," << p.y << "," << tether::common::rad2deg(p.theta);
  return o.str();
}

// The world's rooms as the site file an operator would write: each room's base station and
// its floor as the area to map from there.
std::string writeSiteFile(const tether::sim::World& world, const std::string& out_dir) {
  std::vector<tether::planner::SiteStation> site;
  for (const auto& r : world.rooms) site.push_back({r.name, r.base_station, r.polygon});
  const std::string path = (fs::path(out_dir) / "site.yaml").string();
  std::ofstream(path) << tether::planner::siteYaml(site);
  return path;
}

// The world's floor as the floor plan an operator would have (map-server format), with the
// robots that stand still drawn in as obstacles.
std::string writeWorldFloorPlan(const tether::sim::World& world, const std::string& out_dir,
                                const std::vector<tether::common::Pose2>& parked) {
  return tether::occupancy::saveMapServerFile(
      tether::sim::worldFloorPlan(world, 0.05, parked, world.base.radius),
      (fs::path(out_dir) / "world_floor_plan").string(), world.name);
}

// The radio link's faults and what the relay did (its counts at exit, from its log).
nlohmann::json radioLinkFigures(const std::string& faults_file,
                                const tether::relay::FaultParams& faults,
                                const std::string& out_dir) {
  const auto counts =
      tether::session::relayCounts((fs::path(out_dir) / "logs" / "tether-relay.log").string());
  return {{"faults", tether::session::faultsJson(faults_file, faults)},
          {"radio_link", counts ? *counts : nlohmann::json()}};
}

// What only the launcher knew (the log's repair, the radio link), kept from an existing
// summary when the report is written again.
nlohmann::json launcherFigures(const std::string& out_dir) {
  nlohmann::json kept = nlohmann::json::object();
  std::ifstream in(fs::path(out_dir) / "summary.json");
  if (!in) return kept;
  try {
    const nlohmann::json old = nlohmann::json::parse(in);
    for (const char* key : {"faults", "radio_link", "captures_missing_from_log_before_repair",
                            "captures_appended_to_log"})
      if (old.contains(key)) kept[key] = old[key];
  } catch (const nlohmann::json::exception&) {
    // a damaged summary is rewritten without them
  }
  return kept;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-session: run a simulated session end to end — a two-robot mapping session, or "
      "with --single-robot a single-robot localization walk with a learned map"};
  std::string world_name = "tiny", tracker = "laser", out_dir, map_file;
  double spacing = 0.4, speed = 20.0, stall_s = 60.0, max_sim_s = 0.0;
  int headings = 1, walk_steps = 20;
  unsigned seed = 1;
  bool force = false, view = false, report_only = false, single_robot = false;
  app.add_option("--world", world_name, "World name (sim/worlds/NAME.yaml) or path")
      ->capture_default_str();
  auto* o_spacing =
      app.add_option("--spacing", spacing, "Mapping: seed-spreader lane and waypoint spacing, m")
          ->check(CLI::Range(0.05, 5.0))
          ->capture_default_str();
  auto* o_headings =
      app.add_option("--headings", headings, "Mapping: capture headings per waypoint: 1 or 4")
          ->check(CLI::IsMember({1, 4}))
          ->capture_default_str();
  auto* o_tracker =
      app.add_option("--tracker", tracker, "Mapping: robot tracker: laser, helix or both")
          ->check(CLI::IsMember({"laser", "helix", "both"}))
          ->capture_default_str();
  auto* f_single = app.add_flag(
      "--single-robot", single_robot,
      "Single-robot localization: the explorer alone drives a random walk, fusing odometry with "
      "the visual fixes tether-localize computes from its images with --map");
  auto* o_map =
      app.add_option("--map", map_file, "Single-robot: the learned landmark map (tether-learn)");
  auto* o_steps = app.add_option("--walk-steps", walk_steps, "Single-robot: random-walk steps")
                      ->check(CLI::Range(1, 10000))
                      ->capture_default_str();
  bool map_views = false;
  auto* f_map_views = app.add_flag(
      "--map-views", map_views,
      "Single-robot: at each stop look in the direction where the map has the most landmarks "
      "from the robot's estimate, not in the mapped direction nearest the step's");
  int max_views = 4;
  auto* o_max_views =
      app.add_option("--max-views", max_views,
                     "Single-robot: viewing directions tried at one stop while the localizer "
                     "rejects the view (1: one view per stop, as the paper's walk)")
          ->check(CLI::Range(1, 16))
          ->capture_default_str();
  std::string localize_params;
  auto* o_localize_params =
      app.add_option("--localize-params", localize_params,
                     "Single-robot: YAML localizer parameters for tether-localize (its --params)");
  bool roam = false;
  auto* f_roam = app.add_flag("--roam", roam,
                              "Single-robot: walk anywhere in the free space (default: every "
                              "step ends where the map was learned)");
  o_map->needs(f_single);
  o_steps->needs(f_single);
  f_roam->needs(f_single);
  f_map_views->needs(f_single);
  o_max_views->needs(f_single);
  o_localize_params->needs(f_single);
  std::string stations = "site", floor_plan;
  auto* o_stations =
      app.add_option("--stations", stations,
                     "Mapping: where the base's stations come from: site (the world's rooms, "
                     "written as OUT/site.yaml for tether-base --site) or auto (the base "
                     "chooses each next station at the frontier of its floor map)")
          ->check(CLI::IsMember({"site", "auto"}))
          ->capture_default_str();
  app.add_option("--floor-plan", floor_plan,
                 "A map-server floor plan for the explorer (mapping: plan on it instead of the "
                 "base's FLOOR_MAP; single-robot: the walk's free floor), or 'world': the "
                 "world's own floor exported (default: mapping uses the base's laser, "
                 "single-robot the world's floor)");
  f_single->excludes(o_spacing)->excludes(o_headings)->excludes(o_tracker)->excludes(o_stations);
  app.add_option("--speed", speed, "Simulation time per wall time")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  app.add_option("--seed", seed, "Random seed of the simulator (and of the single-robot walk)")
      ->capture_default_str();
  std::string profile = "realistic";
  app.add_option("--profile", profile,
                 "Sensor profile of the simulator: realistic (real devices' error sources, "
                 "drivers' latency, robot clocks) or ideal (exact geometry)")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  std::string sensors_off;
  app.add_option("--sensor-off", sensors_off,
                 "Switch these error sources off on top of the profile (comma separated, as "
                 "tether-sim --sensor-off)");
  bool free_clocks = false;
  app.add_flag("--free-clocks", free_clocks,
               "realistic: the robots' clocks are left unsynchronised (tether-sim --free-clocks)");
  app.add_option("--out", out_dir, "Session directory, e.g. runs/NAME")->required();
  app.add_flag("--force", force, "Write into an existing session directory (its log is replaced)");
  app.add_flag("--view", view, "Also start tether-view on the session");
  app.add_flag("--report-only", report_only,
               "Only (re)write the report of the existing session in --out from its log (a "
               "directory with a localization_walk.csv is reported as a single-robot session)");
  app.add_option(
         "--max-sim-s", max_sim_s,
         "End the session after this much simulation time, keeping what it has (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stall-timeout", stall_s,
                 "Wall seconds without explorer progress before giving up")
      ->capture_default_str();
  std::string faults_file;
  auto* o_faults = app.add_option(
      "--faults", faults_file,
      "Mapping: a radio link between the robots and the simulator, with the faults of FILE.yaml "
      "(keys loss, burst_outage S@T, delay_ms, jitter_ms, duplicate, reorder, seed, channels; "
      "relay/README.md): the simulator runs on a bus of its own, tether-relay between");
  f_single->excludes(o_faults);
  CLI11_PARSE(app, argc, argv);

  // Everything that can be wrong with the input is checked before anything starts.
  tether::sim::World world;
  try {
    world = tether::sim::loadWorld(world_name);
    tether::sim::World probe = world;
    tether::sim::switchOffErrorSources(probe, splitList(sensors_off));
  } catch (const std::exception& e) {
    std::cerr << "tether-session: " << e.what() << "\n";
    return 2;
  }
  if (report_only) {
    try {
      const bool walk =
          single_robot || fs::exists(fs::path(out_dir) / tether::session::kWalkStopsFile);
      std::cerr << "tether-session: "
                << writeReport(walk, out_dir, world, "report only", map_file, std::nullopt,
                               launcherFigures(out_dir))
                << "\n";
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "tether-session: " << e.what() << "\n";
      return 1;
    }
  }
  std::optional<tether::relay::FaultParams> faults;
  if (!faults_file.empty()) {
    try {
      faults = tether::session::readSessionFaults(faults_file);
    } catch (const std::exception& e) {
      std::cerr << "tether-session: " << e.what() << "\n";
      return 2;
    }
  }
  int landmarks = 0;
  if (single_robot) {
    try {
      if (map_file.empty())
        throw std::runtime_error("--single-robot needs --map MAP (tether-learn)");
      // Read here so that a bad file stops the session before anything starts.
      if (!localize_params.empty()) tether::landmarks::readLocalizerParams(localize_params);
      landmarks = tether::session::loadMapForWorld(map_file, world).landmarkCount();
    } catch (const std::exception& e) {
      std::cerr << "tether-session: " << e.what() << "\n";
      return 2;
    }
  }
  if (fs::exists(out_dir) && !force) {
    std::cerr << "tether-session: output directory '" << out_dir
              << "' exists (use --force to write into it)\n";
    return 2;
  }
  std::error_code ec;
  fs::create_directories(fs::path(out_dir) / "logs", ec);
  if (ec || access(out_dir.c_str(), W_OK) != 0) {
    std::cerr << "tether-session: cannot write to output directory '" << out_dir << "'\n";
    return 2;
  }
  const std::string bin = tether::session::programDir();
  const std::string log_path = (fs::path(out_dir) / "session.lcmlog").string();
  fs::remove(log_path, ec);

  LaunchOptions lo;
  lo.out_dir = out_dir;
  lo.url = tether::session::freshSessionUrl();
  lo.stall_s = stall_s;
  lo.max_sim_s = max_sim_s;
  lo.recorded_log = log_path;
  if (single_robot) {
    lo.unit = "steps";
    lo.shown_counters = {{"fixes used", "fixes_used"}, {"timed out", "fixes_timed_out"}};
    lo.done_reason = "walk done";
    std::cerr << "tether-session: single-robot localization in world " << world.name << ", map "
              << map_file << " (" << landmarks << " landmarks), " << walk_steps << " steps";
  } else {
    lo.shown_counters = {{"captures", "captures"}};
    lo.peer = "base";
    std::cerr << "tether-session: world " << world.name << ", spacing " << spacing << " m, "
              << headings << " heading(s), tracker " << tracker;
  }
  const std::string& url = lo.url;
  // With a radio link the simulator has a bus of its own (another free port).
  std::string sim_url = url;
  while (faults && sim_url == url) sim_url = tether::session::freshSessionUrl();
  std::cerr << ", profile " << profile << ", speed x" << speed << ", seed " << seed << "\n  LCM "
            << url
            << (faults ? " (robots), " + sim_url + " (simulator), radio link " + faults_file : "")
            << "\n  session " << out_dir << "\n";

  SessionLauncher launcher(lo);
  try {
    // The logger gets the large receive buffer too: it records every image.
    launcher.start("lcm-logger", {"lcm-logger", "--lcm-url=" + tether::common::resolveLcmUrl(url),
                                  "--flush-interval=200", "-f", log_path});
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the logger sees everything
    if (faults) {
      auto& relay = launcher.start(
          "tether-relay",
          tether::session::relayCommand(bin + "/tether-relay", url, sim_url, *faults, speed));
      launcher.waitUntilLogged(relay, " <-> ", 10.0);
    }
    const std::string seed_s = std::to_string(seed);
    if (single_robot) {
      // Listening before the first image is taken.
      std::vector<std::string> args{
          bin + "/tether-localize", "--lcm", "--map", map_file, "--lcm-url", url};
      if (!localize_params.empty()) {
        args.push_back("--params");
        args.push_back(localize_params);
      }
      auto& loc = launcher.start("tether-localize", args);
      launcher.waitUntilLogged(loc, "listening on", 60.0);
    }
    std::vector<std::string> sim_args{bin + "/tether-sim",
                                      "--world",
                                      world_name,
                                      "--speed",
                                      std::to_string(speed),
                                      "--seed",
                                      seed_s,
                                      "--profile",
                                      profile,
                                      "--lcm-url",
                                      sim_url};
    if (free_clocks) sim_args.push_back("--free-clocks");
    if (!sensors_off.empty()) {
      sim_args.push_back("--sensor-off");
      sim_args.push_back(sensors_off);
    }
    launcher.start("tether-sim", sim_args);
    // What an operator tells the robots: start poses, stations, a floor plan if there is one.
    if (single_robot && floor_plan.empty()) floor_plan = "world";
    if (floor_plan == "world") {
      // In a single-robot session the simulated base stands parked at its start.
      const std::vector<tether::common::Pose2> parked =
          single_robot ? std::vector<tether::common::Pose2>{world.base_start}
                       : std::vector<tether::common::Pose2>{};
      floor_plan = writeWorldFloorPlan(world, out_dir, parked);
    }
    if (single_robot) {
      const double fix_timeout = std::clamp(kFixWallSeconds * speed, 10.0, 600.0);
      std::vector<std::string> args{bin + "/tether-explorer", "--single-robot", "--start",
                                    startArg(world.explorer_start), "--floor-plan", floor_plan,
                                    "--walk-steps", std::to_string(walk_steps),
                                    "--seed", seed_s, "--fix-timeout", std::to_string(fix_timeout),
                                    "--max-views", std::to_string(max_views),
                                    "--out", out_dir, "--lcm-url", url};
      if (!roam) {
        args.push_back("--walk-area");
        args.push_back(map_file);
      }
      if (map_views) {
        args.push_back("--map");
        args.push_back(map_file);
      }
      launcher.start("tether-explorer", args);
    } else {
      std::vector<std::string> base{bin + "/tether-base", "--start", startArg(world.base_start),
                                    "--tracker", tracker, "--lcm-url", url,
                                    // configured for the scanner the profile simulates
                                    "--laser-model",
                                    profile == "ideal" ? "exact" : "accurange4000"};
      if (stations == "site") {
        base.push_back("--site");
        base.push_back(writeSiteFile(world, out_dir));
      }
      launcher.start("tether-base", base);
      std::vector<std::string> explorer{
          bin + "/tether-explorer", "--start", startArg(world.explorer_start), "--spacing",
          std::to_string(spacing), "--headings", std::to_string(headings), "--out", out_dir,
          "--lcm-url", url};
      if (!floor_plan.empty()) {
        explorer.push_back("--floor-plan");
        explorer.push_back(floor_plan);
      }
      launcher.start("tether-explorer", explorer);
    }
    if (view) {
      launcher.start("tether-view", {bin + "/tether-view", "--world", world_name, "--lcm-url", url,
                                     "--record", (fs::path(out_dir) / "session.mp4").string()});
    }
  } catch (const std::exception& e) {
    std::cerr << "tether-session: " << e.what() << "\n";
    return 1;
  }
  // Which processes belong to this session, for a person (or a test) checking after it.
  launcher.writeChildList();

  const tether::session::LaunchOutcome end = launcher.run();
  std::cerr << "\ntether-session: " << end.stop_reason << "; stopping processes\n";
  launcher.stopAll(end.stop_reason == lo.done_reason);

  int rc = end.rc;
  nlohmann::json extra = nlohmann::json::object();
  if (faults) extra = radioLinkFigures(faults_file, *faults, out_dir);
  if (!single_robot && fs::exists(log_path)) {
    try {
      extra.update(completeTheLog(log_path, out_dir));
    } catch (const std::exception& e) {
      std::cerr << "tether-session: could not complete the log: " << e.what() << "\n";
      if (rc == 0) rc = 1;
    }
  }
  try {
    std::optional<tether::session::LiveProgress> live;
    if (const auto p = launcher.explorerProgress()) live = tether::session::LiveProgress{p->done, p->total};
    const std::string summary =
        writeReport(single_robot, out_dir, world, end.stop_reason, map_file, live, extra);
    std::cerr << "tether-session: report in " << out_dir << " (" << summary << ")\n";
  } catch (const std::exception& e) {
    std::cerr << "tether-session: could not write the report: " << e.what() << "\n";
    if (rc == 0) rc = 1;
  }
  return rc;
}
