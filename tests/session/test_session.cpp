#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "explorer_robot/capture_store.h"

namespace fs = std::filesystem;

namespace {
const std::string kBin = std::string(TETHER_BINARY_DIR) + "/bin";

std::string freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  return d.string();
}

pid_t startSession(const std::string& out, unsigned seed, const std::string& extra = "",
                   const std::string& world = "tiny", const std::string& spacing = "0.5",
                   const std::string& speed = "40") {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string log = out + ".launcher.log";
    freopen(log.c_str(), "w", stderr);
    freopen(log.c_str(), "a", stdout);
    const std::string exe = kBin + "/tether-session";
    const std::string seed_s = std::to_string(seed);
    std::vector<std::string> args = {exe, "--world", world, "--speed", speed, "--seed", seed_s,
                                     "--spacing", spacing, "--out", out};
    if (!extra.empty()) args.push_back(extra);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int waitExit(pid_t pid, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (std::chrono::steady_clock::now() < until) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

nlohmann::json readSummary(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "summary.json");
  REQUIRE(in.good());
  return nlohmann::json::parse(in);
}

std::vector<pid_t> childPids(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "logs" / "children.txt");
  std::vector<pid_t> out;
  std::string name;
  pid_t pid;
  while (in >> name >> pid) out.push_back(pid);
  return out;
}

bool alive(pid_t pid) { return kill(pid, 0) == 0; }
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
  for (pid_t c : childPids(out)) CHECK_FALSE(alive(c));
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
  REQUIRE(sigma.size() == 2);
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
  CHECK(sa["captures"].get<int>() == sb["captures"].get<int>());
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
  while (std::chrono::steady_clock::now() < until && lines() < 3) std::this_thread::sleep_for(std::chrono::milliseconds(200));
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
