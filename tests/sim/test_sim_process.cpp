// Multi-process tests of tether-sim over udpm: a subscriber receives every channel, camera
// requests are answered with the request id echoed, commands move the robot, bad commands are
// counted, bad worlds fail before anything is published, and under the realistic profile the
// drivers publish late and stamp with their robot's clock.
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "common/image_codec.h"
#include "common/laser_scan_lcm.h"
#include "common/lcm_node.h"
#include "sim/simulation.h"
#include "tether/camera_request_t.hpp"
#include "tether/image_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/status_t.hpp"
#include "tether/truth_t.hpp"
#include "tether/velocity_cmd_t.hpp"

namespace {

const std::string kExe = std::string(TETHER_BINARY_DIR) + "/bin/tether-sim";

pid_t spawn(const std::vector<std::string>& args, const std::string& log = "") {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!log.empty()) {
      FILE* f = std::freopen(log.c_str(), "w", stderr);
      (void)f;
    }
    std::vector<char*> argv{const_cast<char*>(kExe.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(kExe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int waitExit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("a subscriber receives every channel of tether-sim over udpm", "[sim][multiprocess]") {
  const std::string url = "udpm://239.255.76.67:17631?ttl=0";
  tether::common::LcmNode node(url, "SIMT_");
  std::map<std::string, int> count;
  tether::truth_t last_truth;
  tether::laser_scan_t first_scan;
  std::map<int64_t, tether::image_t> images;
  tether::status_t last_status;
  auto counter = [&](const std::string& ch) { ++count[ch]; };
  node.subscribe<tether::truth_t>("TRUTH", [&](const tether::truth_t& m, const std::string& ch) {
    counter(ch);
    last_truth = m;
  });
  for (const char* c : {"BASE_ODOM", "EXPLORER_ODOM"}) {
    node.subscribe<tether::odometry_t>(
        c, [&](const tether::odometry_t&, const std::string& ch) { counter(ch); });
  }
  node.subscribe<tether::laser_scan_t>("BASE_LASER",
                                       [&](const tether::laser_scan_t& m, const std::string& ch) {
                                         if (!count[ch]) first_scan = m;
                                         counter(ch);
                                       });
  for (const char* c : {"BASE_CAMERA", "EXPLORER_CAMERA"}) {
    node.subscribe<tether::image_t>(c, [&](const tether::image_t& m, const std::string& ch) {
      counter(ch);
      images[m.request_id] = m;
    });
  }
  node.subscribe<tether::status_t>("STATUS", [&](const tether::status_t& m, const std::string& ch) {
    counter(ch);
    last_status = m;
  });

  // Ideal sensors: the scan must equal the library's exactly (below).
  const pid_t pid = spawn({"--world", "tiny", "--speed", "4", "--seed", "9", "--profile", "ideal",
                           "--lcm-url", url, "--prefix", "SIMT_"});
  REQUIRE(pid > 0);
  auto pump = [&](double seconds, const std::function<bool()>& done) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end && !done()) node.handle(20);
  };
  pump(10, [&] { return count["SIMT_BASE_LASER"] > 0 && count["SIMT_STATUS"] > 0; });

  // Camera requests, answered with the id echoed.
  tether::camera_request_t req{};
  req.camera = "base";
  req.action = tether::camera_request_t::PAN_AND_CAPTURE;
  req.pan = 0.1;
  req.request_id = 77;
  node.publish("CAMERA_REQUEST", req);
  req.camera = "explorer";
  req.action = tether::camera_request_t::CAPTURE;
  req.request_id = 78;
  node.publish("CAMERA_REQUEST", req);
  req.camera = "nobody";
  req.request_id = 79;
  node.publish("CAMERA_REQUEST", req);
  // A good command and two bad ones for the explorer.
  tether::velocity_cmd_t cmd{};
  cmd.v = std::nan("");
  node.publish("EXPLORER_CMD", cmd);
  cmd.v = 40.0;
  node.publish("EXPLORER_CMD", cmd);
  const double x0 = last_truth.poses.size() == 2 ? last_truth.poses[1].x : 0.0;
  cmd.v = 0.3;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(2)) {
    node.publish("EXPLORER_CMD", cmd);
    node.handle(25);
  }
  pump(5, [&] { return images.count(77) && images.count(78); });
  const int64_t status_seen = count["SIMT_STATUS"];
  pump(5, [&] { return count["SIMT_STATUS"] > status_seen + 1; });
  kill(pid, SIGTERM);
  CHECK(waitExit(pid) == 0);

  for (const char* c : {"TRUTH", "BASE_ODOM", "EXPLORER_ODOM", "BASE_LASER", "BASE_CAMERA",
                        "EXPLORER_CAMERA", "STATUS"}) {
    INFO(c);
    CHECK(count[std::string("SIMT_") + c] > 0);
  }
  CHECK(count["SIMT_TRUTH"] > 50);
  REQUIRE(last_truth.num_robots == 2);
  CHECK(last_truth.names[1] == "explorer");
  CHECK(last_truth.poses[1].x > x0 + 0.1);  // the command moved the explorer
  REQUIRE(first_scan.num_ranges == 4096);
  CHECK(first_scan.utime >= 1000000);
  REQUIRE(images.count(77));
  REQUIRE(images.count(78));
  CHECK(images[77].width == 640);
  CHECK(images[77].pan == Approx(0.1));
  CHECK(images[78].width == 320);
  CHECK(tether::common::decodeImage(images[78]).rows == 240);
  CHECK(images[77].utime >= 1000000);
  REQUIRE(last_status.process == "sim");
  std::map<std::string, int64_t> counters;
  for (int i = 0; i < last_status.num_counters; ++i)
    counters[last_status.counter_names[i]] = last_status.counter_values[i];
  // The request for camera "nobody" fails validation; the NaN command too, or the simulator's
  // own check refuses it, as it does the 40 m/s one.
  CHECK(counters["rejected.invalid.CAMERA_REQUEST"] == 1);
  CHECK(counters["camera_requests_rejected"] == 0);
  CHECK(counters["bad_messages"] + counters["commands_rejected"] == 3);
  CHECK(counters["commands_rejected"] >= 1);
  CHECK(counters["commands_accepted"] > 10);

  // The scan is the one the library simulation gives for the same seed at the same sim time.
  tether::sim::SimulationOptions opt;
  opt.seed = 9;
  tether::sim::Simulation sim(tether::sim::loadWorld("tiny"), opt);
  std::vector<float> scan;
  while (sim.utime() < first_scan.utime) {
    if (sim.step().laser_due) scan = sim.laserScan();
  }
  CHECK(sim.utime() == first_scan.utime);
  // Sent in whole millimetres.
  REQUIRE(scan.size() == first_scan.ranges_mm.size());
  for (size_t i = 0; i < scan.size(); ++i)
    CHECK(first_scan.ranges_mm[i] == tether::common::rangeToMillimetres(scan[i]));
}

TEST_CASE("realistic tether-sim: scans stamped at beam 0 arrive after the turn, clocks differ",
          "[sim][multiprocess]") {
  const std::string url = "udpm://239.255.76.67:17633?ttl=0";
  tether::common::LcmNode node(url, "SIMR_");
  int64_t truth_utime = 0;  // the newest TRUTH: simulation time when a message arrives
  std::vector<double> scan_age, odom_lead;
  node.subscribe<tether::truth_t>(
      "TRUTH", [&](const tether::truth_t& m, const std::string&) { truth_utime = m.utime; });
  node.subscribe<tether::laser_scan_t>("BASE_LASER",
                                       [&](const tether::laser_scan_t& m, const std::string&) {
                                         if (truth_utime > 0)
                                           scan_age.push_back(1e-6 * (truth_utime - m.utime));
                                       });
  node.subscribe<tether::odometry_t>("EXPLORER_ODOM",
                                     [&](const tether::odometry_t& m, const std::string&) {
                                       if (truth_utime > 0)
                                         odom_lead.push_back(1e-6 * (m.utime - truth_utime));
                                     });
  const pid_t pid = spawn({"--world", "tiny", "--speed", "2", "--seed", "3", "--free-clocks",
                           "--lcm-url", url, "--prefix", "SIMR_"});
  REQUIRE(pid > 0);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(4);
  while (std::chrono::steady_clock::now() < end && scan_age.size() < 30) node.handle(20);
  kill(pid, SIGTERM);
  CHECK(waitExit(pid) == 0);
  REQUIRE(scan_age.size() >= 10);
  REQUIRE(odom_lead.size() >= 10);
  std::sort(scan_age.begin(), scan_age.end());
  std::sort(odom_lead.begin(), odom_lead.end());
  // A scan is stamped with its first beam and published 20 ms (± 2 ms) after its last, 0.1 s
  // later; TRUTH comes every 20 ms, so the newest one seen is up to 20 ms behind.
  const double scan_median = scan_age[scan_age.size() / 2];
  CHECK(scan_median > 0.1 + 0.020 - 0.020 - 0.006);
  CHECK(scan_median < 0.1 + 0.020 + 0.006);
  // The explorer's free clock runs 0.35 s ahead; odometry arrives 10 ms late.
  const double odom_median = odom_lead[odom_lead.size() / 2];
  CHECK(odom_median > 0.35 - 0.010 - 0.006);
  CHECK(odom_median < 0.35 + 0.020 + 0.006);
}

TEST_CASE("tether-sim refuses a bad world with a named error and publishes nothing",
          "[sim][multiprocess]") {
  const std::string dir = std::string(TETHER_BINARY_DIR) + "/tests/sim";
  const std::string world = dir + "/bad_world_process.yaml";
  std::ofstream(world) << "walls:\n  - {a: [0, 0], b: [0, 0]}\nrooms: []\n";
  const std::string log = dir + "/bad_world_process.log";
  const pid_t pid = spawn({"--world", world, "--lcm-url", "udpm://239.255.76.67:17632?ttl=0"}, log);
  CHECK(waitExit(pid) == 2);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text.find("bad_world_process.yaml") != std::string::npos);
  CHECK(text.find("walls[0]") != std::string::npos);
  CHECK(text.find("zero-length") != std::string::npos);
}

TEST_CASE("tether-sim --snapshot writes the map and both camera images", "[sim][multiprocess]") {
  const std::string dir = std::string(TETHER_BINARY_DIR) + "/tests/sim/snapshot_two_rooms";
  const pid_t pid = spawn({"--world", "two_rooms", "--snapshot", dir});
  REQUIRE(waitExit(pid) == 0);
  for (const char* f : {"map.png", "explorer_camera.png", "base_camera.png"}) {
    INFO(f);
    std::ifstream in(dir + "/" + f, std::ios::binary);
    CHECK(in.good());
  }
}

TEST_CASE("with a key, tether-sim obeys tagged commands only and counts the rest",
          "[sim][multiprocess][auth]") {
  const std::string url = "udpm://239.255.76.67:17637?ttl=0";
  const std::string key = (std::filesystem::temp_directory_path() / "tether_sim_auth.key").string();
  std::ofstream(key) << "c0ffee00112233445566778899aabbccddeeff0011223344556677";
  ::chmod(key.c_str(), 0600);
  tether::common::LcmNode forger(url, "SIMA_");  // on the bus, without the key
  tether::common::LcmNode owner(url, "SIMA_", key);
  tether::truth_t truth;
  tether::status_t status;
  owner.subscribe<tether::truth_t>(
      "TRUTH", [&](const tether::truth_t& m, const std::string&) { truth = m; });
  owner.subscribe<tether::status_t>("STATUS", [&](const tether::status_t& m, const std::string&) {
    if (m.process == "sim") status = m;
  });
  const pid_t pid = spawn({"--world", "tiny", "--speed", "4", "--seed", "3", "--profile", "ideal",
                           "--lcm-url", url, "--prefix", "SIMA_", "--auth-key", key});
  REQUIRE(pid > 0);
  auto drive = [&](tether::common::LcmNode& from, double seconds) {
    tether::velocity_cmd_t cmd{};
    cmd.v = 0.3;
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(seconds)) {
      from.publish("EXPLORER_CMD", cmd);
      owner.handle(25);
      from.handle(0);
    }
    cmd.v = 0.0;
    from.publish("EXPLORER_CMD", cmd);
    for (int i = 0; i < 40; ++i) owner.handle(25);  // it stops and the truth catches up
    return truth.poses.size() == 2 ? truth.poses[1].x : std::nan("");
  };
  for (int i = 0; i < 200 && truth.poses.size() != 2; ++i) owner.handle(25);
  REQUIRE(truth.poses.size() == 2);
  const double x0 = truth.poses[1].x;
  const double x_forged = drive(forger, 2.0);
  const double x_owned = drive(owner, 2.0);
  for (int i = 0; i < 100 && status.utime <= truth.utime; ++i) owner.handle(25);
  kill(pid, SIGTERM);
  CHECK(waitExit(pid) == 0);
  std::remove(key.c_str());

  CHECK(std::abs(x_forged - x0) < 0.005);  // the forged commands moved nothing
  CHECK(x_owned - x_forged > 0.3);         // 2 s at 0.3 m/s simulated 4x faster
  std::map<std::string, int64_t> counters;
  for (int i = 0; i < status.num_counters; ++i)
    counters[status.counter_names[i]] = status.counter_values[i];
  CHECK(counters["bad_messages"] > 10);
}
