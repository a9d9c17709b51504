// Crashes and resume: a tiny mapping session whose explorer is killed outright, or whose
// launcher is, continues with `tether-session --resume DIR` and completes with no capture lost
// or taken twice, its log in two parts read as one, its report's errors those of an unbroken
// session (the world's clock and the robots' poses carried over from the log).
#include <signal.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "explorer_robot/capture_store.h"
#include "tests/session/session_runs.h"

namespace fs = std::filesystem;
using tether::testing::alive;
using tether::testing::childPids;
using tether::testing::freshDir;
using tether::testing::readSummary;
using tether::testing::readText;
using tether::testing::runSessionProgram;
using tether::testing::startSessionProgram;
using tether::testing::waitExit;

namespace {

const std::vector<std::string> kArgs{"--world", "tiny", "--speed",   "30",
                                     "--seed",  "5",    "--spacing", "0.5"};

std::vector<std::string> sessionArgs(const std::string& out) {
  std::vector<std::string> a = kArgs;
  a.insert(a.end(), {"--out", out});
  return a;
}

size_t storedCaptures(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "captures" / "index.csv");
  size_t lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  return lines > 0 ? lines - 1 : 0;
}

// The pid of the session's process `name` (OUT/logs/children.txt), -1 if none.
pid_t childNamed(const std::string& dir, const std::string& name) {
  std::ifstream in(fs::path(dir) / "logs" / "children.txt");
  std::string n;
  pid_t pid = -1;
  while (in >> n >> pid)
    if (n == name) return pid;
  return -1;
}

// Starts a session in `out` and waits until it has stored `captures` captures; the launcher's pid.
pid_t startAndWaitForCaptures(const std::string& out, size_t captures) {
  const pid_t launcher = startSessionProgram(sessionArgs(out), out + ".first.log");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(180);
  while (storedCaptures(out) < captures && std::chrono::steady_clock::now() < until &&
         alive(launcher))
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  REQUIRE(storedCaptures(out) >= captures);
  return launcher;
}

// The resumed session is complete and its record whole.
void checkResumed(const std::string& out) {
  const std::string log = readText(out + ".resume.log");
  INFO("resume log:\n" << log);
  CHECK_THAT(log, Catch::Contains("resuming"));
  const auto s = readSummary(out);
  INFO(s.dump(2).substr(0, 3000));
  CHECK(s["stopped_because"] == "plan done");
  CHECK(s["log_parts"] == 2);
  CHECK(s["captures"].get<int>() >= 6);
  CHECK(s["captures"] == s["captures_planned"]);
  CHECK(s["captures_duplicated"] == 0);
  CHECK(s["captures_in_log"] == s["captures"]);
  CHECK(s["captures"] == static_cast<int>(tether::explorer_robot::CaptureStore(out).size()));
  // Compared with the truth of the same clock: tether's error as in an unbroken session, the
  // odometry's that of a few metres of driving.
  CHECK(s["capture_error"]["fused_cm"]["mean"].get<double>() < 0.5);
  CHECK(s["capture_error"]["odometry_cm"]["mean"].get<double>() < 15.0);
  CHECK(fs::exists(fs::path(out) / "session.1.lcmlog"));
}

}  // namespace

TEST_CASE("a session whose explorer was killed resumes and completes with nothing lost",
          "[session][faults][resume][multiprocess]") {
  const std::string out = freshDir("tether_session_resume_explorer");
  const pid_t launcher = startAndWaitForCaptures(out, 3);
  const pid_t explorer = childNamed(out, "tether-explorer");
  REQUIRE(explorer > 0);
  REQUIRE(kill(explorer, SIGKILL) == 0);
  CHECK(waitExit(launcher, 60.0) == 1);  // a child died
  const size_t before = storedCaptures(out);

  REQUIRE(runSessionProgram({"--resume", out}, out + ".resume.log", 240.0) == 0);
  checkResumed(out);
  CHECK(readSummary(out)["captures"].get<size_t>() > before);

  SECTION("a complete session has nothing to resume, and is not started over by mistake") {
    CHECK(runSessionProgram({"--resume", out}, out + ".again.log", 60.0) == 0);
    CHECK_THAT(readText(out + ".again.log"), Catch::Contains("nothing to resume"));
    CHECK_FALSE(fs::exists(fs::path(out) / "session.2.lcmlog"));
    std::vector<std::string> force = sessionArgs(out);
    force.push_back("--force");
    CHECK(runSessionProgram(force, out + ".force.log", 60.0) == 2);
    CHECK_THAT(readText(out + ".force.log"), Catch::Contains("--resume"));
  }
  SECTION("--resume takes the session's own options") {
    CHECK(runSessionProgram({"--resume", out, "--world", "two_rooms"}, out + ".opt.log", 60.0) ==
          2);
    CHECK_THAT(readText(out + ".opt.log"), Catch::Contains("--world cannot be given anew"));
  }
}

TEST_CASE("a launcher killed outright takes its processes with it, and the session resumes",
          "[session][faults][resume][multiprocess]") {
  const std::string out = freshDir("tether_session_resume_launcher");
  const pid_t launcher = startAndWaitForCaptures(out, 3);
  const std::vector<pid_t> children = childPids(out);
  REQUIRE(children.size() == 4);
  REQUIRE(kill(launcher, SIGKILL) == 0);
  CHECK(waitExit(launcher, 10.0) == 128 + SIGKILL);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  auto anyAlive = [&] {
    return std::any_of(children.begin(), children.end(), [](pid_t c) { return alive(c); });
  };
  while (anyAlive() && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  CHECK_FALSE(anyAlive());

  REQUIRE(runSessionProgram({"--resume", out}, out + ".resume.log", 240.0) == 0);
  checkResumed(out);
}
