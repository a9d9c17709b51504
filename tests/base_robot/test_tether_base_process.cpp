// tether-base end to end over LCM with tether-sim (a udpm port unique to this test): the
// explorer stands at its start pose; TRACKER's eq. 1.1 pose must match TRUTH and FLOOR_MAP the
// room; then this test plays the parked explorer over the typed handshake (RELOCATION: leg
// done, move to the station announced next; EXPLORER_POSE) and the base must drive to station 1
// and re-estimate its pose within the propagated covariance.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/angle.h"
#include "common/channels.h"
#include "common/lcm_convert.h"
#include "common/lcm_node.h"
#include "common/occupancy_grid_lcm.h"
#include "common/relocation.h"
#include "planner/site_file.h"
#include "sim/world.h"
#include "tether/occupancy_grid_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/relocation_t.hpp"
#include "tether/status_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/truth_t.hpp"

using namespace tether;
namespace ch = tether::common::channels;

namespace {

pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

void stop(pid_t pid) {
  if (pid <= 0) return;
  kill(pid, SIGTERM);
  int status = 0;
  for (int i = 0; i < 50; ++i) {
    if (waitpid(pid, &status, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
}

struct Processes {
  pid_t sim = -1, base = -1;
  ~Processes() {
    stop(base);
    stop(sim);
  }
};

// What the test hears on the bus: truth, TRACKER, FLOOR_MAP, RELOCATION and the base's status.
struct BusView {
  explicit BusView(common::LcmNode& lcm) : node(lcm) {
    node.subscribe<tether::relocation_t>(ch::kRelocation,
                                         [this](const tether::relocation_t& m, const std::string&) {
                                           if (auto a = common::baseAnnouncementFromLcm(m))
                                             announced = a;
                                         });
    node.subscribe<tether::occupancy_grid_t>(
        ch::kFloorMap, [this](const tether::occupancy_grid_t& m, const std::string&) {
          floor = common::stationGridFromLcm(m);
        });
    node.subscribe<tether::truth_t>(ch::kTruth,
                                    [this](const tether::truth_t& m, const std::string&) {
                                      for (int i = 0; i < m.num_robots; ++i) {
                                        if (m.names[i] == "base")
                                          truth_base = common::fromLcm(m.poses[i]);
                                        if (m.names[i] == "explorer")
                                          truth_explorer = common::fromLcm(m.poses[i]);
                                      }
                                    });
    node.subscribe<tether::tracker_t>(
        ch::kTracker,
        [this](const tether::tracker_t& m, const std::string&) { trackers.push_back(m); });
    node.subscribe<tether::status_t>(ch::kStatus,
                                     [this](const tether::status_t& m, const std::string&) {
                                       if (m.process != "base") return;
                                       base_state = m.state;
                                       base_detail = m.detail;
                                     });
  }

  // Handles messages for up to `seconds`; true as soon as `done` says so.
  bool runFor(double seconds, const std::function<bool()>& done) {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds) {
      node.handle(20);
      if (done && done()) return true;
    }
    return false;
  }

  common::LcmNode& node;
  std::optional<common::Pose2> truth_base, truth_explorer;
  std::vector<tether::tracker_t> trackers;
  std::string base_state, base_detail;
  std::optional<common::BaseAnnouncement> announced;
  std::optional<common::StationGrid> floor;
};

// 1. Tracking the explorer standing at its start pose.
void checkTrackingAtStart(BusView& bus) {
  bus.runFor(30.0, [&] {
    int valid = 0;
    for (const auto& t : bus.trackers) valid += t.valid ? 1 : 0;
    return valid >= 20 && bus.truth_explorer.has_value();
  });
  REQUIRE(bus.truth_explorer.has_value());
  int valid = 0;
  double worst_pos = 0, worst_head = 0;
  for (const auto& t : bus.trackers) {
    if (!t.valid) continue;
    ++valid;
    const Eigen::Vector3d e =
        common::poseError(common::fromLcm(t.explorer_pose), *bus.truth_explorer);
    worst_pos = std::max(worst_pos, e.head<2>().norm());
    worst_head = std::max(worst_head, std::abs(e.z()));
    CHECK(t.num_used == static_cast<int>(t.used_beams.size()));
    const int method = t.method, laser = tether::tracker_t::LASER;
    CHECK(method == laser);
  }
  INFO("valid " << valid << " of " << bus.trackers.size());
  REQUIRE(valid >= 20);
  CHECK(valid >= static_cast<int>(0.9 * bus.trackers.size()));
  CHECK(worst_pos < 0.015);  // 5 mm base sigma + tracker error
  CHECK(worst_head < common::deg2rad(1.5));
  CHECK(bus.base_state == "tracking");
}

// 2. The floor the base maps from its station: free around the explorer, walls occupied.
void checkStationFloor(BusView& bus) {
  bus.runFor(20.0, [&] { return bus.floor.has_value(); });
  REQUIRE(bus.floor.has_value());
  CHECK(bus.floor->station == 0);
  CHECK(bus.floor->grid.freeAt({2.0, 3.0}));
  CHECK(bus.floor->grid.freeAt(bus.truth_explorer->translation()));
  CHECK(bus.floor->grid.occupiedAt({2.0, 4.0 - 0.5 * bus.floor->grid.resolution}));
}

// 3. Relocation over the typed handshake: the test plays the parked explorer, reports its leg
// done and asks the base to move to the station it announces next.
void relocateToSecondStation(BusView& bus, const sim::World& world) {
  tether::pose_estimate_t ex{};
  ex.pose = common::toLcm(*bus.truth_explorer);
  const Eigen::Matrix3d ex_cov =
      Eigen::Vector3d(1e-4, 1e-4, std::pow(common::deg2rad(0.5), 2)).asDiagonal();
  common::covToArray(ex_cov, ex.cov);
  ex.odometry_pose = ex.pose;
  using Kind = common::ExplorerRequest::Kind;
  bus.runFor(10.0, [&] {
    bus.node.publish(ch::kRelocation,
                     common::toLcm(common::ExplorerRequest{0, Kind::kLegDone, 0, {}}));
    bus.runFor(0.2, {});
    return bus.announced && bus.announced->next_station == 1;
  });
  REQUIRE(bus.announced);
  REQUIRE(bus.announced->next_station == 1);
  CHECK(
      (bus.announced->next_pose.translation() - world.rooms[1].base_station.translation()).norm() <
      1e-6);
  bool relocated = false;
  bool saw_relocating = false;
  for (int k = 0; k < 600 && !relocated; ++k) {
    ex.utime = bus.trackers.empty() ? 0 : bus.trackers.back().utime;
    bus.node.publish(ch::kExplorerPose, ex);
    if (k % 10 == 0) {
      bus.node.publish(ch::kRelocation, common::toLcm(common::ExplorerRequest{
                                            0, Kind::kMoveTo, 1, bus.announced->next_pose}));
    }
    bus.runFor(0.05, {});
    saw_relocating = saw_relocating || bus.base_state == "relocating";
    relocated = saw_relocating && bus.announced &&
                bus.announced->state == common::BaseState::kTracking && bus.announced->station == 1;
  }
  INFO("base state " << bus.base_state << " detail " << bus.base_detail);
  REQUIRE(relocated);
}

// After the move: the base's pose re-estimated within its propagated covariance.
void checkPoseAtSecondStation(BusView& bus, const sim::World& world) {
  bus.trackers.clear();
  bus.runFor(10.0, [&] {
    int n = 0;
    for (const auto& t : bus.trackers) n += t.valid ? 1 : 0;
    return n >= 5;
  });
  REQUIRE(bus.truth_base.has_value());
  REQUIRE_FALSE(bus.trackers.empty());
  const auto& last = bus.trackers.back();
  const Eigen::Vector3d e = common::poseError(common::fromLcm(last.base_pose), *bus.truth_base);
  const Eigen::Matrix3d cov = common::covFromArray(last.base_cov);
  INFO("base error " << e.transpose() << " sd " << cov.diagonal().cwiseSqrt().transpose());
  CHECK(std::sqrt(e.dot(cov.inverse() * e)) < 3.5);
  CHECK((bus.truth_base->translation() - world.rooms[1].base_station.translation()).norm() < 0.15);
  CHECK(cov(0, 0) > 0.005 * 0.005);
}

}  // namespace

TEST_CASE("tether-base over LCM with tether-sim: tracking and relocation", "[base_robot][lcm]") {
  const std::string url = "udpm://239.255.76.67:17643?ttl=0";
  const std::string bin = std::string(TETHER_BINARY_DIR) + "/bin/";
  const sim::World world = sim::loadWorld("two_rooms");
  common::LcmNode node(url, "");
  BusView bus(node);

  Processes procs;
  procs.sim = spawn({bin + "tether-sim", "--world", "two_rooms", "--speed", "4", "--seed", "5",
                     "--lcm-url", url});
  // The site an operator would write: the two rooms' stations (the first is the start).
  const std::string site =
      (std::filesystem::temp_directory_path() / "tether_test_base_site.yaml").string();
  std::ofstream(site) << planner::siteYaml(
      {{"room1", world.rooms[0].base_station, {}}, {"room2", world.rooms[1].base_station, {}}});
  procs.base = spawn(
      {bin + "tether-base", "--lcm-url", url, "--site", site, "--base-sigma", "0.005,0.005,0.3"});
  REQUIRE(procs.sim > 0);
  REQUIRE(procs.base > 0);

  checkTrackingAtStart(bus);
  checkStationFloor(bus);
  relocateToSecondStation(bus, world);
  checkPoseAtSecondStation(bus, world);
}
