// Single-robot mode over LCM (issue 8): tether-sim (tiny), tether-localize --lcm with a map of
// tiny learned from rendered images at known poses, and tether-explorer --single-robot, each a
// process on one unique udpm URL. At every stop of the walk the explorer's fused pose
// (EXPLORER_POSE) is compared with TRUTH: it must stay close, while the odometry-only pose in
// the same messages drifts away.
#include <sys/wait.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "common/angle.h"
#include "common/channels.h"
#include "common/image_codec.h"
#include "common/lcm_convert.h"
#include "common/lcm_node.h"
#include "explorer_robot/map_view_chooser.h"
#include "landmarks/map_file.h"
#include "occupancy/map_server_file.h"
#include "session/child_process.h"
#include "sim/camera_renderer.h"
#include "sim/floor_plan_export.h"
#include "sim/world.h"
#include "tests/explorer_robot/tiny_map_fixture.h"
#include "tether/pose_estimate_t.hpp"
#include "tether/status_t.hpp"
#include "tether/truth_t.hpp"
#include "tether/visual_fix_t.hpp"

namespace fs = std::filesystem;
namespace ch = tether::common::channels;
using tether::common::Pose2;
using tether::session::ChildProcess;

namespace {

const std::string kBin = std::string(TETHER_BINARY_DIR) + "/bin";

struct Row {
  int step = 0;
  int64_t utime = 0;
  std::string outcome;
  int views = 0;
};

std::vector<Row> readStops(const std::string& csv) {
  std::ifstream in(csv);
  REQUIRE(in.good());
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.push_back("");
    return f;
  };
  std::string line;
  std::getline(in, line);
  REQUIRE(line.rfind("step,utime,", 0) == 0);
  const std::vector<std::string> header = split(line);
  auto at = [&](const char* name) {
    const auto k = std::find(header.begin(), header.end(), name);
    REQUIRE(k != header.end());
    return static_cast<std::size_t>(k - header.begin());
  };
  const std::size_t outcome = at("outcome"), views = at("views");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line);
    REQUIRE(f.size() == header.size());
    rows.push_back({std::stoi(f[0]), std::stoll(f[1]), f[outcome], std::stoi(f[views])});
  }
  return rows;
}

bool logSays(const ChildProcess& p, const std::string& text) {
  std::ifstream in(p.logPath());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str().find(text) != std::string::npos;
}

double dist(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

const tether::testing::TinyMap& tinyMap() {
  static const tether::testing::TinyMap tiny = tether::testing::learnTinyMap();
  return tiny;
}

// An empty directory `name` under the temporary directory, with tiny's map saved in it as
// tiny.tlm (returned).
std::string freshDirWithTinyMap(const std::string& name, fs::path* dir) {
  *dir = fs::temp_directory_path() / name;
  fs::remove_all(*dir);
  fs::create_directories(*dir);
  const std::string map_file = (*dir / "tiny.tlm").string();
  tether::landmarks::saveMap(tinyMap().map, map_file);
  return map_file;
}

// Waits up to 20 s for tether-localize --lcm to say it listens.
bool waitListening(ChildProcess& localize) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!logSays(localize, "listening on") && localize.running() &&
         std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return logSays(localize, "listening on");
}

// What the single-robot test hears on the bus: the explorer's truth, its EXPLORER_POSE by
// utime, and its latest status.
struct WalkBus {
  explicit WalkBus(tether::common::LcmNode& node) {
    node.subscribe<tether::truth_t>(ch::kTruth,
                                    [this](const tether::truth_t& m, const std::string&) {
                                      for (int i = 0; i < m.num_robots; ++i)
                                        if (m.names[i] == "explorer")
                                          truth[m.utime] = tether::common::fromLcm(m.poses[i]);
                                    });
    node.subscribe<tether::pose_estimate_t>(
        ch::kExplorerPose,
        [this](const tether::pose_estimate_t& m, const std::string&) { poses[m.utime] = m; });
    node.subscribe<tether::status_t>(ch::kStatus,
                                     [this](const tether::status_t& m, const std::string&) {
                                       if (m.process == "explorer") status = m;
                                     });
  }
  std::map<int64_t, Pose2> truth;
  std::map<int64_t, tether::pose_estimate_t> poses;
  std::optional<tether::status_t> status;
};

// The explorer's last status counters, and the ends of the processes' logs.
struct WalkRun {
  std::map<std::string, int64_t> counters;
  std::string localizer_log, explorer_log, sim_log;
};

// Runs tether-localize --lcm (listening first), tether-sim (tiny) and tether-explorer
// --single-robot for `steps` steps on `url`, logs and the walk in `dir`, until the explorer
// says done (or 60 s).
WalkRun runSingleRobotWalk(const std::string& url, const fs::path& dir, const std::string& map_file,
                           int steps, tether::common::LcmNode& node, WalkBus& bus) {
  // The localizer first: it must be listening before the first image is taken.
  ChildProcess localize("localize",
                        {kBin + "/tether-localize", "--lcm", "--map", map_file, "--lcm-url", url},
                        (dir / "localize.log").string());
  WalkRun run;
  const bool listening = waitListening(localize);
  run.localizer_log = localize.logTail();
  INFO("localizer log:\n" << run.localizer_log);
  REQUIRE(listening);

  ChildProcess sim("sim",
                   // Ideal sensors: stops are matched with TRUTH by their exact simulation time.
                   {kBin + "/tether-sim", "--world", "tiny", "--speed", "10", "--seed", "3",
                    "--profile", "ideal", "--lcm-url", url},
                   (dir / "sim.log").string());
  // The robot is told what an operator would tell it: its start pose and the floor plan (the
  // world's floor with the parked base in it); it never reads the world.
  const tether::sim::World world = tether::sim::loadWorld("tiny");
  const std::string floor_plan = tether::occupancy::saveMapServerFile(
      tether::sim::worldFloorPlan(world, 0.05, {world.base_start}, world.base.radius),
      (dir / "floor").string(), "tiny");
  const Pose2 s0 = world.explorer_start;
  ChildProcess explorer("explorer",
                        {kBin + "/tether-explorer", "--single-robot", "--start",
                         std::to_string(s0.x) + "," + std::to_string(s0.y) + "," +
                             std::to_string(tether::common::rad2deg(s0.theta)),
                         "--floor-plan", floor_plan, "--walk-steps", std::to_string(steps),
                         "--seed", "2", "--out", (dir / "walk").string(), "--lcm-url", url},
                        (dir / "explorer.log").string());
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until && !(bus.status && bus.status->state == "done")) {
    node.handle(50);
    if (!sim.running() || !explorer.running() || !localize.running()) break;
  }
  for (int i = 0; i < 10; ++i) node.handle(20);
  run.explorer_log = explorer.logTail(30);
  run.sim_log = sim.logTail(5);
  INFO("explorer log:\n" << run.explorer_log);
  INFO("sim log:\n" << run.sim_log);
  REQUIRE(bus.status);
  REQUIRE(bus.status->state == "done");
  for (int i = 0; i < bus.status->num_counters; ++i)
    run.counters[bus.status->counter_names[i]] = bus.status->counter_values[i];
  explorer.stop();
  localize.stop();
  sim.stop();
  return run;
}

// At each stop: the distance to the truth of the same simulation time of the fused pose and
// of the odometry-only pose in the EXPLORER_POSE published with the stop; the table in *table.
void stopErrors(const std::vector<Row>& rows, const WalkBus& bus, std::vector<double>* fused,
                std::vector<double>* odo, std::ostringstream* table) {
  for (const Row& r : rows) {
    const auto pe = bus.poses.find(r.utime);
    const auto tr = bus.truth.find(r.utime);
    REQUIRE(pe != bus.poses.end());
    REQUIRE(tr != bus.truth.end());
    fused->push_back(dist(tether::common::fromLcm(pe->second.pose), tr->second));
    odo->push_back(dist(tether::common::fromLcm(pe->second.odometry_pose), tr->second));
    CHECK(r.views >= 1);
    CHECK(r.views <= 4);
    *table << "stop " << r.step << " " << r.outcome << " (" << r.views << " views): fused "
           << 100 * fused->back() << " cm, odometry " << 100 * odo->back() << " cm\n";
  }
}

}  // namespace

TEST_CASE("the map's view chooser turns to the direction the map sees most",
          "[explorer][single_robot]") {
  auto localizer = std::make_shared<const tether::localization::MapLocalizer>(tinyMap().map);
  const auto choose = tether::explorer_robot::mapViewChooser(localizer);
  const std::vector<double> views{0.0, M_PI / 2, M_PI, -M_PI / 2};
  int decided_by_map = 0;
  for (double x = 0.6; x <= 2.0; x += 0.35) {
    for (double y = 0.5; y <= 1.5; y += 0.5) {
      std::vector<int> n;
      for (double h : views) n.push_back(localizer->expectedInView(Pose2(x, y, h)));
      const int most = *std::max_element(n.begin(), n.end());
      for (std::size_t g = 0; g < views.size(); ++g) {
        const double goal = views[g];
        const double v = choose(Pose2(x, y, goal), views, goal);
        const auto k = std::find_if(views.begin(), views.end(),
                                    [&](double h) { return std::abs(h - v) < 1e-9; });
        REQUIRE(k != views.end());
        INFO("at " << x << ", " << y << " goal " << goal << ": counts " << n[0] << " " << n[1]
                   << " " << n[2] << " " << n[3] << ", chose " << v);
        // Never a view with clearly fewer landmarks than the best (slack 3)...
        CHECK(n[k - views.begin()] >= std::min(most, std::max(5, most - 3)));
        // ... and the step's own direction when it is among the best.
        if (n[g] >= std::max(5, most - 3)) CHECK(v == goal);
        decided_by_map += v != goal;
      }
    }
  }
  // In a room with one plain wall the map overrules the step's direction somewhere.
  CHECK(decided_by_map > 0);
  // Far outside the map nothing is expected: the step's direction.
  CHECK(choose(Pose2(9.0, 9.0, 0.0), views, M_PI / 2) == Approx(M_PI / 2));
}

TEST_CASE("single-robot mode over LCM keeps the fused error bounded where odometry drifts",
          "[explorer][single_robot][multiprocess]") {
  fs::path dir;
  const std::string map_file = freshDirWithTinyMap("tether_single_robot", &dir);
  const tether::testing::TinyMap& tiny = tinyMap();
  INFO("map: " << tiny.images << " images, " << tiny.landmarks << " landmarks, learned in "
               << tiny.seconds << " s");
  REQUIRE(tiny.landmarks >= 40);

  const std::string url =
      "udpm://239.255.76.67:" + std::to_string(tether::session::pickFreeUdpPort()) + "?ttl=0";
  const int steps = 30;
  tether::common::LcmNode node(url, "");
  WalkBus bus(node);
  const WalkRun run = runSingleRobotWalk(url, dir, map_file, steps, node, bus);
  INFO("localizer log:\n" << run.localizer_log);
  INFO("explorer log:\n" << run.explorer_log);
  INFO("sim log:\n" << run.sim_log);
  std::map<std::string, int64_t> counters = run.counters;

  const auto rows = readStops((dir / "walk" / "localization_walk.csv").string());
  REQUIRE(rows.size() == static_cast<std::size_t>(steps));
  std::vector<double> fused, odo;
  std::ostringstream table;
  stopErrors(rows, bus, &fused, &odo, &table);
  const double max_fused = *std::max_element(fused.begin(), fused.end());
  double sum_fused = 0.0;
  for (double f : fused) sum_fused += f;
  INFO(table.str() << "counters: fixes_used " << counters["fixes_used"] << ", gated "
                   << counters["fixes_gated"] << ", rejected by the localizer "
                   << counters["fixes_rejected_by_localizer"] << ", extra views "
                   << counters["extra_views"]);
  CHECK(bus.status->done == steps);
  CHECK(counters["fixes_timed_out"] == 0);
  CHECK(counters["stops_without_image"] == 0);
  CHECK(counters["steps_blocked"] == 0);
  // The second half of the walk, where odometry has drifted.
  const std::size_t half = rows.size() / 2;
  double fused_late = 0.0, odo_late = 0.0;
  for (std::size_t k = half; k < rows.size(); ++k) {
    fused_late += fused[k] / (rows.size() - half);
    odo_late += odo[k] / (rows.size() - half);
  }
  const double mean_fused = sum_fused / rows.size();
  INFO("fused: largest " << 100 * max_fused << " cm, mean " << 100 * mean_fused
                         << " cm, second half " << 100 * fused_late << " cm; odometry: second half "
                         << 100 * odo_late << " cm");
  // Bounds from measurements, 30 steps: fused mean 0.4-2.3 cm,
  // largest 1.2-12.7 cm (a fix the localizer got ~10 cm wrong can pass the gate), second half
  // 0.4-3.0 cm; odometry second half 5.8-9.9 cm, once 3.1 (the walk depends on the fresh map
  // and on when fixes arrive); 7-30 fixes used, the rest rejected by the localizer or gated
  // (the spread is the learner's: maps of 51 to 614 landmarks). With the fixes not fused the
  // fused pose is the odometry's and the last three checks fail.
  CHECK(counters["fixes_used"] >= steps / 6);
  CHECK(max_fused < 0.15);
  CHECK(odo_late > 0.025);  // the walk drifted: the test says something
  CHECK(mean_fused < 0.035);
  CHECK(fused_late < 0.045);
  CHECK(odo_late > 1.5 * fused_late);
  CHECK((bus.poses.rbegin()->second.sources & tether::pose_estimate_t::VISUAL) != 0);
}

TEST_CASE("tether-localize --lcm verifies the robot's pose as a start",
          "[explorer][single_robot][localize_start]") {
  fs::path dir;
  const std::string map_file = freshDirWithTinyMap("tether_localize_start", &dir);
  // A view of tiny the full localizer places; rendered as the simulator's camera would.
  const tether::sim::World world = tether::sim::loadWorld("tiny");
  const tether::sim::RobotBody base = tether::sim::robotBody(world.base, world.base_start);
  tether::sim::RenderEffects fx;
  fx.noise_sigma = 2.0;
  std::mt19937_64 rng(9);
  const tether::localization::MapLocalizer full(tinyMap().map);
  std::optional<Pose2> truth;
  cv::Mat image;
  for (double x : {1.0, 1.3, 1.6}) {
    const Pose2 p(x, 1.0, 0.0);
    image = tether::sim::renderCamera(world, p, world.explorer_camera, {base}, fx, &rng);
    tether::localization::LocalizeOptions o;
    o.heading_hint = p.theta;
    if (full.localize(image, o).accepted) {
      truth = p;
      break;
    }
  }
  REQUIRE(truth);
  // A localizer with no bottom-up match at all: only the robot's pose can place the view.
  const std::string params = (dir / "blind.yaml").string();
  std::ofstream(params) << "matcher: {min_prescore: 1.0}\n";
  const std::string url =
      "udpm://239.255.76.67:" + std::to_string(tether::session::pickFreeUdpPort()) + "?ttl=0";
  tether::common::LcmNode node(url, "");
  std::vector<tether::visual_fix_t> fixes;
  node.subscribe<tether::visual_fix_t>(
      ch::kVisualFix,
      [&](const tether::visual_fix_t& m, const std::string&) { fixes.push_back(m); });
  ChildProcess localize("localize",
                        {kBin + "/tether-localize", "--lcm", "--single-views", "--map", map_file,
                         "--params", params, "--lcm-url", url},
                        (dir / "localize.log").string());
  const bool listening = waitListening(localize);
  INFO("localizer log:\n" << localize.logTail());
  REQUIRE(listening);
  auto fixFor = [&](int64_t utime) -> std::optional<tether::visual_fix_t> {
    node.publish(ch::kExplorerCamera,
                 tether::common::encodeImage(image, tether::image_t::PNG, utime));
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < until) {
      node.handle(50);
      for (const auto& f : fixes)
        if (f.utime == utime) return f;
    }
    return std::nullopt;
  };
  // The robot believes it is 4 cm and 0.6 degree off the truth, at the image's time.
  tether::pose_estimate_t pe{};
  pe.utime = 10000000;
  pe.pose = tether::common::toLcm(Pose2(truth->x + 0.03, truth->y - 0.025, truth->theta + 0.01));
  pe.odometry_pose = pe.pose;
  pe.sources = tether::pose_estimate_t::ODOMETRY;
  for (int i = 0; i < 9; ++i) pe.cov[i] = i % 4 == 0 ? 1e-3 : 0.0;
  node.publish(ch::kExplorerPose, pe);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto started = fixFor(pe.utime);
  // Five seconds later the pose is stale: the image alone, which this localizer cannot place.
  const auto alone = fixFor(pe.utime + 5000000);
  localize.stop();
  REQUIRE(started);
  REQUIRE(alone);
  CHECK(started->accepted);
  CHECK(std::hypot(started->pose.x - truth->x, started->pose.y - truth->y) < 0.03);
  CHECK_FALSE(alone->accepted);
  fs::remove_all(dir);
}

TEST_CASE("tether-localize names the file and the problem of a bad input",
          "[explorer][single_robot][localize_cli]") {
  fs::path dir;
  const std::string map_file = freshDirWithTinyMap("tether_localize_cli", &dir);
  const auto& cam = tinyMap().map.headings.front().landmarks.front().camera;
  const std::string good = (dir / "good.png").string(), small = (dir / "small.png").string(),
                    text = (dir / "text.png").string(), missing = (dir / "missing.png").string();
  REQUIRE(cv::imwrite(good, cv::Mat(cam.height, cam.width, CV_8UC1, cv::Scalar(128))));
  REQUIRE(cv::imwrite(small, cv::Mat(cam.height / 2, cam.width / 2, CV_8UC1, cv::Scalar(128))));
  std::ofstream(text) << "not an image\n";
  const std::string out = (dir / "out.txt").string();
  auto run = [&](const std::string& args) {
    const int rc = std::system(
        (kBin + "/tether-localize --map " + map_file + " " + args + " > " + out + " 2>&1").c_str());
    std::ifstream in(out);
    std::stringstream ss;
    ss << in.rdbuf();
    return std::make_pair(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str());
  };
  // Per image: a JSON line with the error, exit code 2 when any image failed.
  auto [rc, said] = run(good + " " + missing + " " + small + " " + text);
  INFO(said);
  CHECK(rc == 2);
  CHECK(said.find("image " + missing + ": no such file") != std::string::npos);
  CHECK(said.find("image " + small) != std::string::npos);
  CHECK(said.find(std::to_string(cam.width)) != std::string::npos);  // the size expected
  CHECK(said.find("image " + text + ": cannot read it") != std::string::npos);
  // A blank image is no error: a rejected estimate.
  CHECK(said.find("\"accepted\":false") != std::string::npos);
  // --fuse: one angle per image after the first.
  std::tie(rc, said) = run("--fuse 90,180 " + good + " " + good);
  CHECK(rc == 1);
  CHECK(said.find("--fuse '90,180': expected 1") != std::string::npos);
  std::tie(rc, said) = run("--fuse 90 " + good);
  CHECK(rc == 1);
  CHECK(said.find("--fuse needs two or more") != std::string::npos);
  std::tie(rc, said) = run("--fuse 90 " + good + " " + good);
  CHECK(rc == 0);
  CHECK(said.find("\"images\"") != std::string::npos);
  // --params: a file that sets an unknown key stops before any image, naming file and key.
  const std::string params = (dir / "params.yaml").string();
  std::ofstream(params) << "min_log_likelihood: 15\n";
  std::tie(rc, said) = run("--params " + params + " " + good);
  CHECK(rc == 1);
  CHECK(said.find(params) != std::string::npos);
  CHECK(said.find("min_log_likelihood") != std::string::npos);
  CHECK(said.find("\"image\"") == std::string::npos);
  std::ofstream(params) << "min_log_likelihood_ratio: 15\n";
  std::tie(rc, said) = run("--params " + params + " " + good);
  CHECK(rc == 0);
  CHECK(said.find("\"passes_except_ratio\"") != std::string::npos);
  // --sightings and --draw: the search's landmarks in the JSON, and a drawing twice the size.
  const fs::path drawings = dir / "drawings";
  std::tie(rc, said) = run("--sightings --draw " + drawings.string() + " " + good);
  CHECK(rc == 0);
  CHECK(said.find("\"sightings\":[") != std::string::npos);
  const cv::Mat drawn = cv::imread((drawings / "good_fix.png").string());
  REQUIRE_FALSE(drawn.empty());
  CHECK(drawn.cols == 2 * cam.width);
  CHECK(drawn.rows == 2 * cam.height);
  std::tie(rc, said) = run("--lcm --draw " + drawings.string());
  CHECK(rc == 1);
  CHECK(said.find("--sightings and --draw are for image files") != std::string::npos);
  fs::remove_all(dir);
}
