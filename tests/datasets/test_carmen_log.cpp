#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/angle.h"
#include "datasets/carmen_log.h"
#include "tests/shared_data.h"
#include "tracker/laser_target_tracker.h"

using namespace tether;

namespace {
tracker::LaserScan toScan(const datasets::CarmenScan& s) {
  std::vector<float> r = s.ranges;
  for (auto& v : r) {
    if (v >= datasets::kCarmenNoReturn) v = 0.0f;
  }
  return tracker::LaserScan::uniform(std::move(r), s.angle_min, s.angle_increment, 0.0,
                                     datasets::kCarmenNoReturn);
}
}  // namespace

TEST_CASE("CARMEN FLASER lines parse into ranges and beam angles", "[carmen]") {
  const auto s = datasets::parseFlaserLine(
      "FLASER 3 1.5 2.25 50 0.5 -1 0.25 0.4 -0.9 0.2 12.5 host 12.6", "x.log", 7);
  REQUIRE(s.ranges.size() == 3);
  CHECK(s.ranges[1] == Approx(2.25));
  CHECK(s.laser_pose.x == Approx(0.5));
  CHECK(s.laser_pose.theta == Approx(0.25));
  CHECK(s.odom_pose.y == Approx(-0.9));
  CHECK(s.timestamp == Approx(12.5));
  CHECK(s.line == 7);
  // An odd count includes both ends of the 180° field of view.
  CHECK(s.angle_min == Approx(-common::kPi / 2));
  CHECK(s.angle_min + 2 * s.angle_increment == Approx(common::kPi / 2));
  std::string line = "FLASER 180 ";
  for (int i = 0; i < 180; ++i) line += "1 ";
  const auto e = datasets::parseFlaserLine(line + "0 0 0 0 0 0 1 h 1", "x.log", 1);
  CHECK(e.angle_increment == Approx(common::deg2rad(1.0)));
}

TEST_CASE("malformed CARMEN lines and files give errors naming them", "[carmen]") {
  CHECK_THROWS_WITH(datasets::parseFlaserLine("FLASER 3 1 2", "a.log", 4),
                    Catch::Contains("a.log:4") && Catch::Contains("range 2"));
  CHECK_THROWS_WITH(datasets::parseFlaserLine("FLASER 2 1 x 0 0 0 0 0 0 1", "a.log", 5),
                    Catch::Contains("'x'"));
  CHECK_THROWS_WITH(datasets::parseFlaserLine("FLASER -2 1", "a.log", 6),
                    Catch::Contains("beam count"));
  CHECK_THROWS_WITH(datasets::readCarmenLog("/nonexistent/none.log.gz"),
                    Catch::Contains("none.log.gz"));
  // A file that is not gzip data.
  const auto tmp = std::filesystem::temp_directory_path() / "tether_test_carmen_bad.log.gz";
  { std::ofstream(tmp) << "FLASER 1 1 0 0 0 0 0 0 1\n"; }
  CHECK_THROWS_WITH(datasets::readCarmenLog(tmp.string()), Catch::Contains("gzip"));
  std::filesystem::remove(tmp);
  // Plain text logs are read too; other message types are counted, not parsed.
  const auto txt = std::filesystem::temp_directory_path() / "tether_test_carmen.log";
  { std::ofstream(txt) << "# comment\nODOM 1 2 3 0 0 0 1 h 1\nFLASER 2 1 2 0 0 0 0 0 0 1 h 1\n"; }
  const auto log = datasets::readCarmenLog(txt.string());
  CHECK(log.scans.size() == 1);
  CHECK(log.other_lines == 2);
  CHECK(log.scans[0].line == 3);
  std::filesystem::remove(txt);
}

TEST_CASE("laser tracker reports no target in a real CARMEN building log", "[carmen][realdata]") {
  if (!testing::requireSharedData("carmen/intel-corrected.log.gz")) return;
  const auto log =
      datasets::readCarmenLog(testing::sharedDataDir() + "/carmen/intel-corrected.log.gz");
  REQUIRE(log.scans.size() == 910);
  CHECK(log.scans[0].ranges.size() == 180);
  // Default thresholds, whole-scan search: these buildings hold no target.
  const tracker::LaserTargetTracker t;
  int detections = 0, valid_beams = 0;
  for (const auto& s : log.scans) {
    const auto scan = toScan(s);
    for (int i = 0; i < scan.size(); ++i) valid_beams += scan.valid(i) ? 1 : 0;
    detections += t.detect(scan) ? 1 : 0;
  }
  CHECK(valid_beams > 100000);  // the scans really hold data
  CHECK(detections == 0);
}
