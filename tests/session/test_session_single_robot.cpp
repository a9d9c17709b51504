// tether-session --single-robot: the launcher of a single-robot localization session. A map of
// tiny learned from rendered images at known poses (the fixture of the explorer's single-robot
// test), then the whole session — logger, localizer, simulator, explorer — on its own port,
// judged by its summary.json against ground truth; and the input errors it must report before
// it starts anything.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "landmarks/camera_info.h"
#include "landmarks/map_file.h"
#include "session/map_check.h"
#include "sim/world.h"
#include "tests/explorer_robot/tiny_map_fixture.h"
#include "tests/session/session_runs.h"

namespace fs = std::filesystem;
using namespace tether::testing;

namespace {

// The tiny map, learned once per test process.
const std::string& tinyMapFile() {
  static const std::string file = [] {
    const fs::path dir = fs::path(freshDir("tether_session_single_robot_map"));
    fs::create_directories(dir);
    const TinyMap tiny = learnTinyMap();
    INFO("map: " << tiny.images << " images, " << tiny.landmarks << " landmarks, learned in "
                 << tiny.seconds << " s");
    REQUIRE(tiny.landmarks >= 40);
    const std::string f = (dir / "tiny.tlm").string();
    tether::landmarks::saveMap(tiny.map, f);
    return f;
  }();
  return file;
}

double stat(const nlohmann::json& s, const std::string& which, const std::string& what) {
  return s["stop_error"][which][what].get<double>();
}

}  // namespace

TEST_CASE("a single-robot session localizes with the learned map and beats odometry",
          "[session][single_robot][multiprocess]") {
  const std::string map = tinyMapFile();
  const std::string out = freshDir("tether_session_single_robot");
  const int steps = 20;
  const int rc = runSessionProgram(
      {"--single-robot", "--map", map, "--world", "tiny", "--walk-steps", std::to_string(steps),
       "--seed", "1", "--speed", "30", "--max-views", "1", "--out", out},
      out + ".launcher.log", 90.0);
  INFO("launcher log:\n" << readText(out + ".launcher.log"));
  INFO("explorer log:\n" << readText(out + "/logs/tether-explorer.log"));
  REQUIRE(rc == 0);
  const nlohmann::json s = readSummary(out);
  INFO(s.dump(2));
  CHECK(s["mode"] == "single_robot");
  CHECK(s["stopped_because"] == "walk done");
  CHECK(s["steps"]["done"].get<int>() == steps);
  CHECK(s["steps"]["planned"].get<int>() == steps);
  CHECK(s["steps"]["blocked"].get<int>() == 0);
  CHECK(s["stop_error"]["fused_cm"]["n"].get<int>() == steps);
  // A timed-out fix means the fix timeout the launcher set does not cover the localizer's time.
  CHECK(s["fixes"]["timed_out"].get<int>() == 0);
  CHECK(s["fixes"]["no_image"].get<int>() == 0);
  // Under the realistic profile (camera tilt on the uneven floor, lens and mounting errors) a
  // 20-stop walk's mean lands within about 1.5 cm of the walk target of 5 cm from run to run;
  // the bound leaves that room. A fix the
  // localizer got ~10 cm wrong can pass the EKF's gate, hence the room left
  // on the largest error, which also bounds the final stop's (one sample, no bound of its own). The
  // odometry's drift differs from run to run (the controllers run on the wall clock), and so does
  // the share of views the localizer rejects: the fused mean has come out at 0.46-0.77 of the
  // odometry's. Without fused fixes the fused pose is the odometry's (a ratio of 1) and the
  // comparison fails.
  CHECK(s["fixes"]["used"].get<int>() >= steps / 5);
  CHECK(stat(s, "fused_cm", "mean") < 6.5);
  CHECK(stat(s, "fused_cm", "max") < 15.0);
  CHECK(stat(s, "fused_cm", "mean") < 0.85 * stat(s, "odometry_cm", "mean"));
  CHECK(s["distance_m"].get<double>() > 2.0);
  // The explorer's and the simulator's last words are in the log.
  CHECK(s["processes"]["explorer"]["state"] == "done");
  // The launcher keeps the walk where the map was learned.
  CHECK(readText(out + "/logs/tether-explorer.log").find("stops kept where " + map) !=
        std::string::npos);
  CHECK(s["processes"].contains("sim"));
  for (pid_t c : childPids(out)) CHECK_FALSE(alive(c));
  CHECK(childPids(out).size() == 4);
  for (const char* f : {"trajectories.png", "localization_error.png", "session.lcmlog"}) {
    INFO(f);
    CHECK(fs::exists(fs::path(out) / f));
    CHECK(fs::file_size(fs::path(out) / f) > 1000);
  }

  // The report rewritten from the directory alone says the same.
  REQUIRE(runSessionProgram({"--report-only", "--out", out}, out + ".report.log", 30.0) == 0);
  const nlohmann::json again = readSummary(out);
  CHECK(again["mode"] == "single_robot");
  CHECK(again["stop_error"] == s["stop_error"]);
  CHECK(again["fixes"] == s["fixes"]);
}

TEST_CASE("a robot that looks again after a rejected view gets fused multi-view fixes",
          "[session][single_robot][multiprocess]") {
  const std::string map = tinyMapFile();
  const std::string out = freshDir("tether_session_single_robot_look_again");
  const int steps = 20;
  const int rc = runSessionProgram(
      {"--single-robot", "--map", map, "--world", "tiny", "--walk-steps", std::to_string(steps),
       "--seed", "1", "--speed", "30", "--out", out},  // four views at most: the default
      out + ".launcher.log", 120.0);
  INFO("launcher log:\n" << readText(out + ".launcher.log"));
  const std::string localizer_log = readText(out + "/logs/tether-localize.log");
  INFO("localizer log:\n" << localizer_log);
  REQUIRE(rc == 0);
  const nlohmann::json s = readSummary(out);
  INFO(s.dump(2));
  CHECK(s["steps"]["done"].get<int>() == steps);
  CHECK(s["fixes"]["timed_out"].get<int>() == 0);
  // tiny has a plain wall: with one view a third to a half of the stops are rejected (above), so
  // some stops look again, each at most in all four directions.
  const int views = s["views"]["total"].get<int>();
  const int again = s["views"]["stops_looked_again"].get<int>();
  CHECK(again >= 1);
  CHECK(views >= steps + again);
  CHECK(views <= 4 * steps);
  // The localizer fused the later views of a stop with the earlier ones (its last log line:
  // "N images (M fused with earlier ones of the same place), ...").
  const auto at = localizer_log.find(" fused with earlier ones");
  REQUIRE(at != std::string::npos);
  const auto open = localizer_log.rfind('(', at);
  REQUIRE(open != std::string::npos);
  const int fused = std::stoi(localizer_log.substr(open + 1, at - open - 1));
  // Every extra view (the robot turned on the spot) joins the rejected earlier ones (so may the
  // view of a stop whose step was a turn on the spot after a rejected fix).
  CHECK(fused >= views - steps);
  CHECK(fused < views);
  // The estimate stays as good as with one view (bounds of the test above).
  CHECK(stat(s, "fused_cm", "mean") < 6.5);
  CHECK(stat(s, "fused_cm", "mean") < 0.85 * stat(s, "odometry_cm", "mean"));
  CHECK(s["fixes"]["used"].get<int>() >= steps / 5);
}

TEST_CASE("a single-robot session refuses a missing or unfit map and mapping options up front",
          "[session][single_robot][multiprocess]") {
  const fs::path dir = fs::path(freshDir("tether_session_single_robot_errors"));
  fs::create_directories(dir);
  const std::string out = (dir / "run").string();
  const std::string log = (dir / "launcher.log").string();
  auto run = [&](std::vector<std::string> args) {
    args.insert(args.end(), {"--world", "tiny", "--out", out});
    return runSessionProgram(args, log, 30.0);
  };

  const std::string missing = (dir / "no_such.tlm").string();
  CHECK(run({"--single-robot", "--map", missing}) == 2);
  CHECK(readText(log).find("'" + missing + "' does not exist") != std::string::npos);
  CHECK_FALSE(fs::exists(out));

  const std::string corrupt = (dir / "corrupt.tlm").string();
  std::ofstream(corrupt) << "not a map\n";
  CHECK(run({"--single-robot", "--map", corrupt}) == 2);
  CHECK(readText(log).find(corrupt) != std::string::npos);
  CHECK(readText(log).find("tether-landmark-map") != std::string::npos);
  CHECK_FALSE(fs::exists(out));

  // A map of another camera (tiny's explorer camera is 320x240).
  tether::landmarks::LandmarkMap other;
  other.camera = tether::landmarks::CameraInfo::fromHfov(640, 480, 1.0);
  const std::string unfit = (dir / "other_camera.tlm").string();
  tether::landmarks::saveMap(other, unfit);
  CHECK(run({"--single-robot", "--map", unfit}) == 2);
  const std::string said = readText(log);
  INFO(said);
  CHECK(said.find("'" + unfit + "' does not fit") != std::string::npos);
  CHECK(said.find("640x480") != std::string::npos);
  CHECK(said.find("320x240") != std::string::npos);
  CHECK_FALSE(fs::exists(out));

  // Same size, another lens.
  other.camera = tether::landmarks::CameraInfo::fromHfov(320, 240, 1.4);
  tether::landmarks::saveMap(other, unfit);
  CHECK(run({"--single-robot", "--map", unfit}) == 2);
  CHECK(readText(log).find("focal length") != std::string::npos);
  CHECK_FALSE(fs::exists(out));

  // Localizer parameters with a typo: named (file and key) before anything starts.
  const std::string params = (dir / "localize.yaml").string();
  std::ofstream(params) << "min_found_fraktion: 0.6\n";
  CHECK(run({"--single-robot", "--map", missing, "--localize-params", params}) == 2);
  CHECK(readText(log).find(params) != std::string::npos);
  CHECK(readText(log).find("min_found_fraktion") != std::string::npos);
  CHECK_FALSE(fs::exists(out));

  // Options of the other mode, and a single-robot session without a map.
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"--single-robot", "--map", missing, "--spacing", "0.5"},
           {"--single-robot", "--map", missing, "--headings", "4"},
           {"--single-robot", "--map", missing, "--tracker", "helix"},
           {"--map", missing},
           {"--walk-steps", "5"},
           {"--roam"},
           {"--localize-params", params},
           {"--single-robot"}}) {
    std::string line;
    for (const auto& a : args) line += a + " ";
    INFO(line);
    CHECK(run(args) != 0);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("a map learned from undistorted images fits the camera of its calibration",
          "[session][single_robot]") {
  const fs::path dir = fs::path(freshDir("tether_session_calibrated_map"));
  fs::create_directories(dir);
  tether::landmarks::LandmarkMap map = tether::landmarks::loadMap(tinyMapFile());
  const tether::sim::World world = tether::sim::loadWorld("tiny");
  const double fx = map.camera.fx;
  // Undistortion with every pixel valid shortens the focal length of the map's pinhole; the
  // camera it was learned from is the calibration's.
  tether::common::CameraCalibration cal;
  cal.width = map.camera.width;
  cal.height = map.camera.height;
  cal.intrinsics = {0.996 * fx, 0.996 * fx, map.camera.cx + 10, map.camera.cy - 2};
  cal.distortion = {-0.27, 0.02, 0.001, 0.0, 0.16};
  map.calibration = cal;
  map.camera.fx = map.camera.fy = 0.94 * fx;
  const std::string ok = (dir / "calibrated.tlm").string();
  tether::landmarks::saveMap(map, ok);
  CHECK(tether::session::loadMapForWorld(ok, world).landmarkCount() == map.landmarkCount());
  // A calibration of another lens does not fit.
  map.calibration->intrinsics.fx = map.calibration->intrinsics.fy = 0.9 * fx;
  const std::string bad = (dir / "other_lens.tlm").string();
  tether::landmarks::saveMap(map, bad);
  CHECK_THROWS_WITH(tether::session::loadMapForWorld(bad, world),
                    Catch::Contains("does not fit") && Catch::Contains("focal length"));
}
