// The disk-full stop: a session whose explorer finds no room for its captures stops with a
// clear message, its capture index consistent, and `--resume DIR` completes it
// once there is room. (--reserve-mb larger than the disk stands in for a full one; the write
// path itself is tested in tests/explorer_robot/test_capture_store.cpp.)
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "explorer_robot/capture_store.h"
#include "tests/session/session_runs.h"

using tether::testing::freshDir;
using tether::testing::readSummary;
using tether::testing::readText;
using tether::testing::runSessionProgram;

TEST_CASE("a session stops when its disk is full and completes once there is room",
          "[session][faults][disk][multiprocess]") {
  const std::string out = freshDir("tether_session_disk_full");
  const std::vector<std::string> args{"--world", "tiny",      "--speed", "30",    "--seed",
                                      "3",       "--spacing", "0.5",     "--out", out};
  std::vector<std::string> full = args;
  full.insert(full.end(), {"--reserve-mb", "1e9"});  // a petabyte kept free: never room
  const int rc = runSessionProgram(full, out + ".full.log", 240.0);
  const std::string log = readText(out + ".full.log");
  INFO("launcher log:\n" << log);
  CHECK(rc == 1);
  CHECK_THAT(log, Catch::Contains("disk is full"));
  CHECK_THAT(log, Catch::Contains("MB free"));
  const auto stopped = readSummary(out);
  CHECK(stopped["stopped_because"] == "explorer's disk full");
  CHECK(stopped["captures"] == 0);
  CHECK(tether::explorer_robot::CaptureStore(out).size() == 0);  // the index reads back

  // Room again (the reserve back to its default): the session goes on from its index.
  REQUIRE(runSessionProgram({"--resume", out, "--reserve-mb", "50"}, out + ".again.log", 240.0) ==
          0);
  const auto done = readSummary(out);
  INFO(done.dump(2).substr(0, 4000));
  CHECK(done["stopped_because"] == "plan done");
  CHECK(done["captures"].get<int>() >= 6);
  CHECK(done["captures"] == done["captures_planned"]);
  CHECK(done["captures_duplicated"] == 0);
}
