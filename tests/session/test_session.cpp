#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "explorer_robot/capture_store.h"
#include "session/session_report.h"
#include "sim/world.h"
#include "tests/session/session_runs.h"

namespace fs = std::filesystem;
using tether::testing::alive;
using tether::testing::childPids;
using tether::testing::freshDir;
using tether::testing::readSummary;
using tether::testing::waitExit;

namespace {

pid_t startSession(const std::string& out, unsigned seed, const std::string& extra = "",
                   const std::string& world = "tiny", const std::string& spacing = "0.5",
                   const std::string& speed = "40") {
  std::vector<std::string> args = {
      "--world",   world,   "--speed", speed, "--seed", std::to_string(seed),
      "--spacing", spacing, "--out",   out};
  if (!extra.empty()) args.push_back(extra);
  return tether::testing::startSessionProgram(args, out + ".launcher.log");
}

}  // namespace

TEST_CASE("a tiny session completes with accurate fused capture poses", "[session][multiprocess]") {
  const std::string out = freshDir("tether_session_tiny");
  const pid_t pid = startSession(out, 3);
  const int rc = waitExit(pid, 110.0);
  INFO("launcher log: " << out << ".launcher.log");
  REQUIRE(rc == 0);
  const auto s = readSummary(out);
  INFO(s.dump(2));
  CHECK(s["captures"].get<int>() >= 6);
  CHECK(s["capture_error"]["fused_cm"]["mean"].get<double>() <= 2.0);
  CHECK(s["capture_error"]["fused_cm"]["mean"].get<double>() <
        s["capture_error"]["odometry_cm"]["mean"].get<double>());
  CHECK(fs::exists(fs::path(out) / "session.lcmlog"));
  CHECK(fs::exists(fs::path(out) / "trajectories.png"));
  CHECK(fs::exists(fs::path(out) / "odometry_error.png"));
  tether::explorer_robot::CaptureStore store(out);
  CHECK(static_cast<int>(store.size()) == s["captures"].get<int>());
  // A complete record: what the logger missed was appended from the capture store.
  CHECK(s["captures_in_log"] == s["captures"]);
  CHECK(s["captures_planned"] == s["captures"]);
  CHECK(s["captures_missing_from_log_before_repair"].get<int>() >= 0);
  for (pid_t c : childPids(out)) CHECK_FALSE(alive(c));
  // The waypoints reported are those the launcher received live; when the log's last STATUS
  // says otherwise (a datagram the logger lost), the summary says so.
  REQUIRE(s["waypoints"]["done"] == s["waypoints"]["total"]);
  CHECK_FALSE(s.contains("warnings"));
  const int total = s["waypoints"]["total"];
  tether::session::writeSessionReport(out, tether::sim::loadWorld("tiny"), "plan done",
                                      tether::session::LiveProgress{total + 1, total + 1});
  const auto again = readSummary(out);
  CHECK(again["waypoints"]["done"] == total + 1);
  CHECK(again["waypoints"]["logged_done"] == total);
  REQUIRE(again["warnings"].size() == 1);
  CHECK(again["warnings"][0].get<std::string>().find("misses the explorer's last STATUS") !=
        std::string::npos);
}

TEST_CASE("a two-room session moves the explorer ahead, relocates the base and maps both rooms",
          "[session][multiprocess]") {
  const std::string out = freshDir("tether_session_two_rooms");
  const pid_t pid = startSession(out, 2, "", "two_rooms", "0.8", "60");
  const int rc = waitExit(pid, 150.0);
  INFO("launcher log: " << out << ".launcher.log");
  REQUIRE(rc == 0);
  const auto s = readSummary(out);
  INFO(s.dump(2));
  CHECK(s["stopped_because"] == "plan done");
  CHECK(s["profile"] == "realistic");  // the default, as the simulator reported it
  CHECK(s["waypoints"]["done"] == s["waypoints"]["total"]);
  CHECK(s["base"]["relocations"].get<int>() == 1);
  // The robots never touch (the base stands in the doorway the explorer must pass).
  CHECK(s["processes"]["sim"]["counters"]["collisions_explorer"].get<int>() == 0);
  CHECK(s["processes"]["sim"]["counters"]["collisions_base"].get<int>() == 0);
  // Room 2's captures carry the relocated base's uncertainty, still a few cm at most.
  CHECK(s["capture_error"]["fused_cm"]["max"].get<double>() <= 5.0);
  CHECK(s["capture_error"]["fused_cm"]["mean"].get<double>() <
        s["capture_error"]["odometry_cm"]["mean"].get<double>());
  const auto sigma = s["base"]["sigma_m_by_station"];
  REQUIRE(sigma.size() >= 2);
  CHECK(sigma[1].get<double>() > 0.0);
  CHECK(sigma[1].get<double>() < 0.15);
  tether::explorer_robot::CaptureStore store(out);
  std::set<int> legs;
  for (const auto& r : store.records()) legs.insert(r.leg);
  CHECK(legs == std::set<int>{0, 1});
}

TEST_CASE("two sessions on one host do not interfere", "[session][multiprocess]") {
  const std::string a = freshDir("tether_session_a"), b = freshDir("tether_session_b");
  const pid_t pa = startSession(a, 5);
  const pid_t pb = startSession(b, 6);
  REQUIRE(waitExit(pa, 200.0) == 0);
  REQUIRE(waitExit(pb, 200.0) == 0);
  const auto sa = readSummary(a), sb = readSummary(b);
  // Each log holds one simulator's truth: a cross-talking bus would mix two explorers' poses and
  // make the fused error (against the other session's truth) large.
  CHECK(sa["capture_error"]["fused_cm"]["mean"].get<double>() <= 2.0);
  CHECK(sb["capture_error"]["fused_cm"]["mean"].get<double>() <= 2.0);
  // Each leg is planned on its base's own laser grid, which differs a little with the seed.
  CHECK(sa["captures"].get<int>() >= 6);
  CHECK(std::abs(sa["captures"].get<int>() - sb["captures"].get<int>()) <= 2);
}

TEST_CASE("Ctrl-C ends every child and keeps the captures", "[session][multiprocess]") {
  const std::string out = freshDir("tether_session_sigint");
  const pid_t pid = startSession(out, 7);
  // Wait for the first captures, then interrupt.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(90);
  const fs::path index = fs::path(out) / "captures" / "index.csv";
  auto lines = [&] {
    std::ifstream in(index);
    return static_cast<int>(std::count(std::istreambuf_iterator<char>(in), {}, '\n'));
  };
  while (std::chrono::steady_clock::now() < until && lines() < 3)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  REQUIRE(lines() >= 3);
  const auto children = childPids(out);
  REQUIRE(children.size() >= 4);
  kill(pid, SIGINT);
  const int rc = waitExit(pid, 30.0);
  CHECK(rc == 130);
  for (pid_t c : children) CHECK_FALSE(alive(c));
  tether::explorer_robot::CaptureStore store(out);
  CHECK(store.size() >= 2);
  CHECK(fs::exists(fs::path(out) / "summary.json"));
}
