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
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>
#include <thread>

#include "common/angle.h"
#include "common/lcm_log_reader.h"
#include "common/lcm_node.h"
#include "explorer_robot/capture_store.h"
#include "localization/localizer_params_reader.h"
#include "occupancy/map_server_file.h"
#include "planner/site_file.h"
#include "session/capture_log_repair.h"
#include "session/localization_report.h"
#include "session/map_check.h"
#include "session/radio_link.h"
#include "session/resume_point.h"
#include "session/session_launcher.h"
#include "session/session_options.h"
#include "session/session_report.h"
#include "session/walk_stops.h"
#include "sim/floor_plan_export.h"
#include "sim/sensor_profile.h"
#include "sim/simulation.h"
#include "sim/world.h"
#include "tracker/helix_calibration.h"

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

// "a,b" -> {"a", "b"} (empty: none).
std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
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
                            "captures_appended_to_log", "flood", "launcher_rejected", "log_parts"})
      if (old.contains(key)) kept[key] = old[key];
  } catch (const nlohmann::json::exception&) {
    // a damaged summary is rewritten without them
  }
  return kept;
}

using Options = tether::session::SessionOptions;

// The world, the mode and each mode's own options; returns --single-robot for later exclusions.
CLI::Option* addSessionOptions(CLI::App& app, Options& o) {
  app.add_option("--world", o.world_name, "World name (sim/worlds/NAME.yaml) or path")
      ->capture_default_str();
  auto* o_spacing =
      app.add_option("--spacing", o.spacing, "Mapping: seed-spreader lane and waypoint spacing, m")
          ->check(CLI::Range(0.05, 5.0))
          ->capture_default_str();
  auto* o_headings =
      app.add_option("--headings", o.headings, "Mapping: capture headings per waypoint: 1 or 4")
          ->check(CLI::IsMember({1, 4}))
          ->capture_default_str();
  auto* o_tracker =
      app.add_option("--tracker", o.tracker, "Mapping: robot tracker: laser, helix or both")
          ->check(CLI::IsMember({"laser", "helix", "both"}))
          ->capture_default_str();
  auto* f_single = app.add_flag(
      "--single-robot", o.single_robot,
      "Single-robot localization: the explorer alone drives a random walk, fusing odometry with "
      "the visual fixes tether-localize computes from its images with --map");
  auto* o_map =
      app.add_option("--map", o.map_file, "Single-robot: the learned landmark map (tether-learn)");
  auto* o_steps = app.add_option("--walk-steps", o.walk_steps, "Single-robot: random-walk steps")
                      ->check(CLI::Range(1, 10000))
                      ->capture_default_str();
  auto* f_map_views = app.add_flag(
      "--map-views", o.map_views,
      "Single-robot: at each stop look in the direction where the map has the most landmarks "
      "from the robot's estimate, not in the mapped direction nearest the step's");
  auto* o_max_views =
      app.add_option("--max-views", o.max_views,
                     "Single-robot: viewing directions tried at one stop while the localizer "
                     "rejects the view (1: one view per stop, as the paper's walk)")
          ->check(CLI::Range(1, 16))
          ->capture_default_str();
  auto* o_localize_params =
      app.add_option("--localize-params", o.localize_params,
                     "Single-robot: YAML localizer parameters for tether-localize (its --params)");
  auto* f_roam = app.add_flag("--roam", o.roam,
                              "Single-robot: walk anywhere in the free space (default: every "
                              "step ends where the map was learned)");
  o_map->needs(f_single);
  o_steps->needs(f_single);
  f_roam->needs(f_single);
  f_map_views->needs(f_single);
  o_max_views->needs(f_single);
  o_localize_params->needs(f_single);
  auto* o_stations =
      app.add_option("--stations", o.stations,
                     "Mapping: where the base's stations come from: site (the world's rooms, "
                     "written as OUT/site.yaml for tether-base --site) or auto (the base "
                     "chooses each next station at the frontier of its floor map)")
          ->check(CLI::IsMember({"site", "auto"}))
          ->capture_default_str();
  app.add_option("--floor-plan", o.floor_plan,
                 "A map-server floor plan for the explorer (mapping: plan on it instead of the "
                 "base's FLOOR_MAP; single-robot: the walk's free floor), or 'world': the "
                 "world's own floor exported (default: mapping uses the base's laser, "
                 "single-robot the world's floor)");
  auto* o_reserve = app.add_option("--reserve-mb", o.reserve_mb,
                                   "Mapping: MB kept free on the disk of --out; the explorer "
                                   "stops there, its captures kept (--resume DIR once there is "
                                   "room)")
                        ->check(CLI::Range(0.0, 1e9))
                        ->capture_default_str();
  f_single->excludes(o_spacing)->excludes(o_headings)->excludes(o_tracker)->excludes(o_stations);
  f_single->excludes(o_reserve);
  return f_single;
}

// The simulator, the session directory and the run's limits (added after the session options:
// --help lists them in this order).
void addRunOptions(CLI::App& app, Options& o, CLI::Option* f_single) {
  app.add_option("--speed", o.speed, "Simulation time per wall time")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "Random seed of the simulator (and of the single-robot walk)")
      ->capture_default_str();
  app.add_option("--profile", o.profile,
                 "Sensor profile of the simulator: realistic (real devices' error sources, "
                 "drivers' latency, robot clocks) or ideal (exact geometry)")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  app.add_option("--sensor-off", o.sensors_off,
                 "Switch these error sources off on top of the profile (comma separated, as "
                 "tether-sim --sensor-off)");
  app.add_flag("--free-clocks", o.free_clocks,
               "realistic: the robots' clocks are left unsynchronised (tether-sim --free-clocks)");
  auto* o_out = app.add_option("--out", o.out_dir, "Session directory, e.g. runs/NAME");
  auto* o_resume = app.add_option(
      "--resume", o.resume_dir,
      "Mapping: continue the session in DIR where it stopped (Ctrl-C, a process that died, a "
      "full disk): the options it started with (DIR/session_options.json), the world and the "
      "robots where the log left them, the captures it has; the log goes on in a part of its "
      "own (session.N.lcmlog). Only --speed, --stall-timeout, --max-sim-s, --reserve-mb and "
      "--view may be given anew");
  o_out->excludes(o_resume);
  f_single->excludes(o_resume);
  app.add_flag("--force", o.force,
               "Write into an existing session directory that holds no captures (its log is "
               "replaced); a session with captures is continued with --resume")
      ->excludes(o_resume);
  app.add_flag("--view", o.view, "Also start tether-view on the session");
  app.add_flag("--report-only", o.report_only,
               "Only (re)write the report of the existing session in --out from its log (a "
               "directory with a localization_walk.csv is reported as a single-robot session)");
  app.add_option(
         "--max-sim-s", o.max_sim_s,
         "End the session after this much simulation time, keeping what it has (0: no limit)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--stall-timeout", o.stall_s,
                 "Wall seconds without explorer progress before giving up")
      ->capture_default_str();
  auto* o_faults = app.add_option(
      "--faults", o.faults_file,
      "Mapping: a radio link between the robots, with the faults of FILE.yaml (keys loss, "
      "burst_outage S@T, delay_ms, jitter_ms, duplicate, reorder, seed, channels; "
      "relay/README.md): the explorer on a bus of its own, wired to its simulated hardware, "
      "tether-relay carrying what the robots say to each other");
  f_single->excludes(o_faults);
  // An option, not a faults-file key: the flood is no fault of the radio link (it needs no
  // second bus) and one number says all of it.
  app.add_option("--flood", o.flood_hz,
                 "Mapping: a hostile host on the robots' bus for the whole run: tether-flood "
                 "publishes RATE bad messages per second (at most 2000) on every channel")
      ->check(CLI::Range(0.0, 2000.0))
      ->excludes(f_single);
  app.add_option("--auth-key", o.auth_key,
                 "Key file authenticating the command channels of every process "
                 "(common/message_auth.h; passed on as $TETHER_AUTH_KEY)");
}

// What the checks before the start found and the session needs.
struct Inputs {
  tether::sim::World world;
  std::optional<tether::relay::FaultParams> faults;
  int landmarks = 0;
  std::optional<tether::session::ResumePoint> resume;  // --resume: where the session stood
};

// The world and the sensor switches; an exit code if they are wrong.
std::optional<int> loadWorld(const Options& o, tether::sim::World& world) {
  try {
    world = tether::sim::loadWorld(o.world_name);
    tether::sim::World probe = world;
    tether::sim::switchOffErrorSources(probe, splitList(o.sensors_off));
  } catch (const std::exception& e) {
    std::cerr << "tether-session: " << e.what() << "\n";
    return 2;
  }
  return std::nullopt;
}

int reportOnly(const Options& o, const tether::sim::World& world) {
  try {
    const bool walk =
        o.single_robot || fs::exists(fs::path(o.out_dir) / tether::session::kWalkStopsFile);
    std::cerr << "tether-session: "
              << writeReport(walk, o.out_dir, world, "report only", o.map_file, std::nullopt,
                             launcherFigures(o.out_dir))
              << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tether-session: " << e.what() << "\n";
    return 1;
  }
}

// How many captures DIR's capture index holds (0 when it has none).
size_t storedCaptures(const std::string& dir) {
  if (!fs::exists(fs::path(dir) / "captures" / "index.csv")) return 0;
  return tether::explorer_robot::CaptureStore(dir).size();
}

// The session directory: a new one, an existing one with --force that holds no captures, or
// the one --resume continues; an exit code if it is none of them or cannot be written.
std::optional<int> checkSessionDir(const Options& o) {
  const bool resuming = !o.resume_dir.empty();
  if (fs::exists(o.out_dir) && !o.force && !resuming) {
    std::cerr << "tether-session: output directory '" << o.out_dir << "' exists (--resume "
              << o.out_dir << " continues its session, --force writes into it)\n";
    return 2;
  }
  if (!resuming && !o.single_robot) {
    try {
      if (const size_t n = storedCaptures(o.out_dir)) {
        std::cerr << "tether-session: '" << o.out_dir << "' holds " << n
                  << " captures of an earlier session: --resume " << o.out_dir
                  << " continues it (remove its captures/ to start again)\n";
        return 2;
      }
    } catch (const std::exception& e) {
      std::cerr << "tether-session: " << e.what() << "\n";
      return 2;
    }
  }
  std::error_code ec;
  fs::create_directories(fs::path(o.out_dir) / "logs", ec);
  if (ec || access(o.out_dir.c_str(), W_OK) != 0) {
    std::cerr << "tether-session: cannot write to output directory '" << o.out_dir << "'\n";
    return 2;
  }
  return std::nullopt;
}

// --resume DIR: the options DIR's session started with, and those of the command line that may
// change (the pace, the limits, the viewer); an exit code when it cannot be resumed.
std::optional<int> resumedOptions(const CLI::App& app, Options& o) {
  static const std::set<std::string> anew{"--speed", "--stall-timeout", "--max-sim-s",
                                          "--view",  "--reserve-mb",    "--resume"};
  for (const CLI::Option* opt : app.get_options()) {
    if (opt->count() > 0 && !anew.count(opt->get_name())) {
      std::cerr << "tether-session: --resume takes the session's options from " << o.resume_dir
                << "/" << tether::session::kOptionsFile << "; " << opt->get_name()
                << " cannot be given anew\n";
      return 2;
    }
  }
  Options saved;
  try {
    saved = tether::session::loadSessionOptions(o.resume_dir);
  } catch (const std::exception& e) {
    std::cerr << "tether-session: cannot resume: " << e.what() << "\n";
    return 2;
  }
  if (saved.single_robot) {
    std::cerr << "tether-session: " << o.resume_dir
              << " is a single-robot walk; --resume continues mapping sessions (run the walk "
                 "again)\n";
    return 2;
  }
  if (app.count("--speed")) saved.speed = o.speed;
  if (app.count("--stall-timeout")) saved.stall_s = o.stall_s;
  if (app.count("--max-sim-s")) saved.max_sim_s = o.max_sim_s;
  if (app.count("--reserve-mb")) saved.reserve_mb = o.reserve_mb;
  saved.view = o.view;
  saved.resume_dir = saved.out_dir = o.resume_dir;
  o = saved;
  return std::nullopt;
}

// --resume: where the session stood, from its log (every part of it).
std::optional<int> readResumePoint(const Options& o, Inputs& in) {
  const std::string log = (fs::path(o.out_dir) / "session.lcmlog").string();
  if (tether::session::sessionFinished(o.out_dir)) {
    std::cerr << "tether-session: " << o.out_dir << " is complete (its plan is done); nothing to "
              << "resume\n";
    return 0;
  }
  try {
    if (!fs::exists(log)) throw std::runtime_error("no session.lcmlog in " + o.out_dir);
    in.resume = tether::session::resumePoint(tether::session::readSessionLog(log));
  } catch (const std::exception& e) {
    std::cerr << "tether-session: cannot resume " << o.out_dir << ": " << e.what() << "\n";
    return 2;
  }
  const auto& r = *in.resume;
  std::ostringstream at;
  at << std::fixed << std::setprecision(1)
     << 1e-6 * static_cast<double>(r.sim_utime - tether::sim::SimulationOptions{}.start_utime);
  std::cerr << "tether-session: resuming " << o.out_dir << " at " << at.str() << " s, station "
            << r.station << ", " << storedCaptures(o.out_dir) << " captures stored\n";
  return std::nullopt;
}

// The faults file, the map and the session directory; an exit code if any is wrong.
std::optional<int> checkInputs(const Options& o, Inputs& in) {
  if (!o.faults_file.empty()) {
    try {
      in.faults = tether::session::readSessionFaults(o.faults_file);
    } catch (const std::exception& e) {
      std::cerr << "tether-session: " << e.what() << "\n";
      return 2;
    }
  }
  if (o.single_robot) {
    try {
      if (o.map_file.empty())
        throw std::runtime_error("--single-robot needs --map MAP (tether-learn)");
      // Read here so that a bad file stops the session before anything starts.
      if (!o.localize_params.empty()) tether::localization::readLocalizerParams(o.localize_params);
      in.landmarks = tether::session::loadMapForWorld(o.map_file, in.world).landmarkCount();
    } catch (const std::exception& e) {
      std::cerr << "tether-session: " << e.what() << "\n";
      return 2;
    }
  }
  if (!o.auth_key.empty()) {
    try {
      tether::common::MessageAuthenticator::fromKeyFile(o.auth_key);  // a bad key stops it here
    } catch (const std::exception& e) {
      std::cerr << "tether-session: " << e.what() << "\n";
      return 2;
    }
    // Every process the launcher starts reads the key from there (LcmNode).
    setenv("TETHER_AUTH_KEY", fs::absolute(o.auth_key).c_str(), 1);
  }
  return checkSessionDir(o);
}

// The launcher's settings for the mode; prints the first part of the banner line.
LaunchOptions launchOptions(const Options& o, const Inputs& in, const std::string& log_path) {
  LaunchOptions lo;
  lo.out_dir = o.out_dir;
  lo.url = tether::session::freshSessionUrl();
  lo.stall_s = o.stall_s;
  lo.max_sim_s = o.max_sim_s;
  lo.recorded_log = log_path;
  if (o.single_robot) {
    lo.unit = "steps";
    lo.shown_counters = {{"fixes used", "fixes_used"}, {"timed out", "fixes_timed_out"}};
    lo.done_reason = "walk done";
    std::cerr << "tether-session: single-robot localization in world " << in.world.name << ", map "
              << o.map_file << " (" << in.landmarks << " landmarks), " << o.walk_steps << " steps";
  } else {
    lo.shown_counters = {{"captures", "captures"}};
    lo.peer = "base";
    std::cerr << "tether-session: world " << in.world.name << ", spacing " << o.spacing << " m, "
              << o.headings << " heading(s), tracker " << o.tracker;
  }
  return lo;
}

void startLocalizer(SessionLauncher& launcher, const Options& o, const std::string& bin,
                    const std::string& url) {
  // Listening before the first image is taken.
  std::vector<std::string> args{
      bin + "/tether-localize", "--lcm", "--map", o.map_file, "--lcm-url", url};
  if (!o.localize_params.empty()) {
    args.push_back("--params");
    args.push_back(o.localize_params);
  }
  auto& loc = launcher.start("tether-localize", args);
  launcher.waitUntilLogged(loc, "listening on", 60.0);
}

void startSim(SessionLauncher& launcher, const Options& o, const Inputs& in, const std::string& bin,
              const std::string& url) {
  std::vector<std::string> sim_args{bin + "/tether-sim",
                                    "--world",
                                    o.world_name,
                                    "--speed",
                                    std::to_string(o.speed),
                                    "--seed",
                                    std::to_string(o.seed),
                                    "--profile",
                                    o.profile,
                                    "--lcm-url",
                                    url};
  if (o.free_clocks) sim_args.push_back("--free-clocks");
  if (in.resume) {
    const auto& r = *in.resume;
    sim_args.insert(sim_args.end(),
                    {"--resume-at", std::to_string(r.sim_utime + tether::session::kResumeGapUs),
                     "--base-start", tether::session::poseArg(r.base_truth), "--explorer-start",
                     tether::session::poseArg(r.explorer_truth)});
  }
  if (!o.sensors_off.empty()) {
    sim_args.push_back("--sensor-off");
    sim_args.push_back(o.sensors_off);
  }
  launcher.start("tether-sim", sim_args);
}

void startWalkingExplorer(SessionLauncher& launcher, const Options& o, const Inputs& in,
                          const std::string& bin, const std::string& url,
                          const std::string& floor_plan) {
  const double fix_timeout = std::clamp(kFixWallSeconds * o.speed, 10.0, 600.0);
  std::vector<std::string> args{bin + "/tether-explorer",
                                "--single-robot",
                                "--start",
                                tether::session::poseArg(in.world.explorer_start),
                                "--floor-plan",
                                floor_plan,
                                "--walk-steps",
                                std::to_string(o.walk_steps),
                                "--seed",
                                std::to_string(o.seed),
                                "--fix-timeout",
                                std::to_string(fix_timeout),
                                "--max-views",
                                std::to_string(o.max_views),
                                "--out",
                                o.out_dir,
                                "--lcm-url",
                                url};
  if (!o.roam) {
    args.push_back("--walk-area");
    args.push_back(o.map_file);
  }
  if (o.map_views) {
    args.push_back("--map");
    args.push_back(o.map_file);
  }
  launcher.start("tether-explorer", args);
}

void startMappingRobots(SessionLauncher& launcher, const Options& o, const Inputs& in,
                        const std::string& bin, const std::string& url,
                        const std::string& explorer_url, const std::string& floor_plan) {
  using tether::session::poseArg;
  // Resumed: where the robots' own estimates left them (session/resume_point.h).
  const auto& r = in.resume;
  std::vector<std::string> base{
      bin + "/tether-base", "--start", poseArg(r ? r->base_pose : in.world.base_start), "--tracker",
      o.tracker, "--lcm-url", url,
      // configured for the scanner the profile simulates
      "--laser-model", o.profile == "ideal" ? "exact" : "accurange4000",
      // and the helix table of the camera the profile simulates
      "--helix-calibration",
      o.profile == "ideal" ? tether::tracker::HelixCalibration::defaultPath()
                           : tether::tracker::HelixCalibration::realisticPath()};
  if (o.stations == "site") {
    base.push_back("--site");
    base.push_back(writeSiteFile(in.world, o.out_dir));
  }
  if (r) {
    base.insert(base.end(), {"--base-sigma", tether::session::sigmaArg(r->base_cov), "--station",
                             std::to_string(r->station)});
  }
  launcher.start("tether-base", base);
  std::vector<std::string> explorer{bin + "/tether-explorer",
                                    "--start",
                                    poseArg(r ? r->explorer_pose : in.world.explorer_start),
                                    "--spacing",
                                    std::to_string(o.spacing),
                                    "--headings",
                                    std::to_string(o.headings),
                                    "--out",
                                    o.out_dir,
                                    "--reserve-mb",
                                    std::to_string(o.reserve_mb),
                                    "--lcm-url",
                                    explorer_url};
  if (!floor_plan.empty()) {
    explorer.push_back("--floor-plan");
    explorer.push_back(floor_plan);
  }
  if (r) explorer.insert(explorer.end(), {"--odometry-start", poseArg(r->explorer_odometry)});
  launcher.start("tether-explorer", explorer);
}

// Every process of the session, in the order they must listen; throws when one fails to start.
void startProcesses(SessionLauncher& launcher, const Options& o, const Inputs& in,
                    const std::string& url, const std::string& explorer_url,
                    const std::string& log_path) {
  const std::string bin = tether::session::programDir();
  // The logger gets the large receive buffer too: it records every image. Mapping, every image
  // the explorer's camera sends is a capture, and CAPTURE carries it: the logger leaves out the
  // camera's copy (lcmtypes/README.md).
  std::vector<std::string> logger{"lcm-logger", "--lcm-url=" + tether::common::resolveLcmUrl(url),
                                  "--flush-interval=200", "-f"};
  if (!o.single_robot) logger.insert(logger.end(), {"-v", "-c", "EXPLORER_CAMERA"});
  logger.push_back(log_path);
  launcher.start("lcm-logger", logger);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the logger sees everything
  if (in.faults) {
    // The explorer's own hardware is wired to it; between the robots is the radio.
    const std::string relay = bin + "/tether-relay";
    auto& wire = launcher.start("explorer-wiring",
                                tether::session::wiringCommand(relay, url, explorer_url, o.speed));
    launcher.waitUntilLogged(wire, " <-> ", 10.0);
    auto& radio = launcher.start(
        "tether-relay",
        tether::session::relayCommand(relay, url, explorer_url, *in.faults, o.speed));
    launcher.waitUntilLogged(radio, " <-> ", 10.0);
  }
  if (o.single_robot) startLocalizer(launcher, o, bin, url);
  startSim(launcher, o, in, bin, url);
  // What an operator tells the robots: start poses, stations, a floor plan if there is one.
  std::string floor_plan = o.floor_plan;
  if (o.single_robot && floor_plan.empty()) floor_plan = "world";
  if (floor_plan == "world") {
    // In a single-robot session the simulated base stands parked at its start.
    const std::vector<tether::common::Pose2> parked =
        o.single_robot ? std::vector<tether::common::Pose2>{in.world.base_start}
                       : std::vector<tether::common::Pose2>{};
    floor_plan = writeWorldFloorPlan(in.world, o.out_dir, parked);
  }
  if (o.single_robot) {
    startWalkingExplorer(launcher, o, in, bin, url, floor_plan);
  } else {
    startMappingRobots(launcher, o, in, bin, url, explorer_url, floor_plan);
  }
  if (o.flood_hz > 0) {
    auto& flood = launcher.start(
        "tether-flood",
        tether::session::floodCommand(bin + "/tether-flood", url, o.flood_hz, o.seed));
    launcher.waitUntilLogged(flood, "flooding", 10.0);
  }
  if (o.view) {
    launcher.start("tether-view", {bin + "/tether-view", "--world", o.world_name, "--lcm-url", url,
                                   "--record", (fs::path(o.out_dir) / "session.mp4").string()});
  }
}

// After the processes stopped: the log completed, the report written; the exit code.
int report(const SessionLauncher& launcher, const Options& o, const Inputs& in,
           const tether::session::LaunchOutcome& end, const std::string& log_path) {
  int rc = end.rc;
  nlohmann::json extra = nlohmann::json::object();
  if (in.faults) extra = radioLinkFigures(o.faults_file, *in.faults, o.out_dir);
  extra["launcher_rejected"] = launcher.rejects();
  extra["log_parts"] = tether::common::logParts(log_path).size();
  if (o.flood_hz > 0) {
    const auto sent =
        tether::session::relayCounts((fs::path(o.out_dir) / "logs" / "tether-flood.log").string());
    extra["flood"] = sent ? *sent : nlohmann::json();
  }
  if (!o.single_robot && fs::exists(log_path)) {
    try {
      extra.update(completeTheLog(log_path, o.out_dir));
    } catch (const std::exception& e) {
      std::cerr << "tether-session: could not complete the log: " << e.what() << "\n";
      if (rc == 0) rc = 1;
    }
  }
  try {
    std::optional<tether::session::LiveProgress> live;
    if (const auto p = launcher.explorerProgress())
      live = tether::session::LiveProgress{p->done, p->total};
    const std::string summary =
        writeReport(o.single_robot, o.out_dir, in.world, end.stop_reason, o.map_file, live, extra);
    std::cerr << "tether-session: report in " << o.out_dir << " (" << summary << ")\n";
  } catch (const std::exception& e) {
    std::cerr << "tether-session: could not write the report: " << e.what() << "\n";
    if (rc == 0) rc = 1;
  }
  return rc;
}

// The log part this run records into: a resumed session's next part; a new session's first,
// with the parts of an earlier log in the directory removed.
std::string logPartOfThisRun(const std::string& first_part, bool resuming) {
  const auto parts = tether::common::logParts(first_part);
  if (resuming) return tether::common::nextLogPart(parts.back());
  std::error_code ec;
  for (const auto& p : parts) fs::remove(p, ec);
  return first_part;
}

int run(const Options& o, const Inputs& in) {
  const std::string log_path = (fs::path(o.out_dir) / "session.lcmlog").string();
  const std::string part = logPartOfThisRun(log_path, in.resume.has_value());
  if (!in.resume && !o.single_robot) {
    try {
      tether::session::saveSessionOptions(o, o.out_dir);  // what --resume continues
    } catch (const std::exception& e) {
      std::cerr << "tether-session: " << e.what() << "\n";
      return 2;
    }
  }

  const LaunchOptions lo = launchOptions(o, in, part);
  const std::string& url = lo.url;
  // With a radio link the explorer has a bus of its own (another free port).
  std::string explorer_url = url;
  while (in.faults && explorer_url == url) explorer_url = tether::session::freshSessionUrl();
  std::cerr << ", profile " << o.profile << ", speed x" << o.speed << ", seed " << o.seed
            << (in.resume ? ", resumed into " + fs::path(part).filename().string() : "")
            << "\n  LCM " << url
            << (in.faults ? " (simulator, base), " + explorer_url + " (explorer), radio link " +
                                o.faults_file
                          : "")
            << "\n  session " << o.out_dir << "\n";

  SessionLauncher launcher(lo);
  try {
    startProcesses(launcher, o, in, url, explorer_url, part);
  } catch (const std::exception& e) {
    std::cerr << "tether-session: " << e.what() << "\n";
    return 1;
  }
  // Which processes belong to this session, for a person (or a test) checking after it.
  launcher.writeChildList();

  const tether::session::LaunchOutcome end = launcher.run();
  std::cerr << "\ntether-session: " << end.stop_reason << "; stopping processes\n";
  launcher.stopAll(end.stop_reason == lo.done_reason);
  return report(launcher, o, in, end, log_path);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-session: run a simulated session end to end — a two-robot mapping session, or "
      "with --single-robot a single-robot localization walk with a learned map"};
  Options o;
  CLI::Option* f_single = addSessionOptions(app, o);
  addRunOptions(app, o, f_single);
  CLI11_PARSE(app, argc, argv);

  if (o.out_dir.empty() && o.resume_dir.empty()) {
    std::cerr << "tether-session: --out DIR is needed (or --resume DIR)\n" << app.help();
    return 2;
  }
  if (!o.resume_dir.empty()) {
    if (const auto rc = resumedOptions(app, o)) return *rc;
  }

  // Everything that can be wrong with the input is checked before anything starts.
  Inputs in;
  if (const auto rc = loadWorld(o, in.world)) return *rc;
  if (o.report_only) return reportOnly(o, in.world);
  if (const auto rc = checkInputs(o, in)) return *rc;
  if (!o.resume_dir.empty()) {
    if (const auto rc = readResumePoint(o, in)) return *rc;
  }
  return run(o, in);
}
