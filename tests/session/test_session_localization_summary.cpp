// The single-robot report's parts without processes: the walk's stops file read back from what
// the explorer's writer (explorer_robot/localization_walk.h) produces, and the summary of stops
// against a known true track.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/angle.h"
#include "explorer_robot/localization_walk.h"
#include "session/localization_summary.h"
#include "session/walk_stops.h"

namespace fs = std::filesystem;
using namespace tether::session;
using tether::common::Pose2;
using tether::explorer_robot::FixOutcome;
using tether::explorer_robot::WalkStopRecord;

namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

WalkStopRecord record(int step, int64_t utime, const Pose2& fused, const Pose2& odo,
                      FixOutcome outcome, std::optional<Pose2> fix, int views = 1) {
  WalkStopRecord r;
  r.views = views;
  r.step = step;
  r.utime = utime;
  r.image_utime = utime - 1000;
  r.fused = fused;
  r.odometry = odo;
  r.outcome = outcome;
  if (fix) r.fix = tether::common::PoseWithCovariance{*fix, Eigen::Matrix3d::Identity() * 1e-4};
  return r;
}

}  // namespace

TEST_CASE("the walk's stops are read back as the explorer writes them", "[session][walk_stops]") {
  const std::string text = tether::explorer_robot::walkStopCsvHeader() + "\n" +
                           walkStopCsvLine(record(1, 2000000, {1.0, 2.0, 0.5}, {1.1, 2.2, 0.6},
                                                  FixOutcome::kUsed, Pose2(0.99, 2.01, 0.49))) +
                           "\n" +
                           walkStopCsvLine(record(2, 4000000, {1.5, 2.0, -3.0}, {1.7, 2.1, 3.1},
                                                  FixOutcome::kTimedOut, std::nullopt, 3)) +
                           "\n";
  const auto rows = readWalkStops(writeFile("tether_walk_stops.csv", text));
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].step == 1);
  CHECK(rows[0].utime == 2000000);
  CHECK(rows[0].image_utime == 1999000);
  CHECK(rows[0].fused.x == Approx(1.0));
  CHECK(rows[0].odometry.y == Approx(2.2));
  REQUIRE(rows[0].fix);
  CHECK(rows[0].fix->theta == Approx(0.49));
  CHECK(rows[0].outcome == "used");
  CHECK(rows[1].fused.theta == Approx(-3.0));
  CHECK_FALSE(rows[1].fix);
  CHECK(rows[1].outcome == "timed_out");
  CHECK(rows[0].views == 1);
  CHECK(rows[1].views == 3);
  // A file of an explorer that wrote no views column: one view per stop.
  const std::string old_header =
      "step,utime,image_utime,reached,x,y,theta,odom_x,odom_y,"
      "odom_theta,fix_x,fix_y,fix_theta,outcome";
  const auto old_rows = readWalkStops(
      writeFile("tether_walk_stops_old.csv", old_header + "\n1,2,1,1,0,0,0,0,0,0,,,,no_image\n"));
  REQUIRE(old_rows.size() == 1);
  CHECK(old_rows[0].views == 1);
}

TEST_CASE("a damaged stops file is refused with the file, line and column",
          "[session][walk_stops]") {
  const std::string header = tether::explorer_robot::walkStopCsvHeader();
  const std::string line = walkStopCsvLine(
      record(1, 2000000, {1, 2, 0}, {1, 2, 0}, FixOutcome::kRejectedByLocalizer, Pose2(3, 3, 0)));
  auto error = [](const std::string& path) {
    try {
      readWalkStops(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string no_column = writeFile("tether_walk_stops_bad1.csv", "step,utime\n1,2\n");
  CHECK(error(no_column).find(no_column + ": the header has no column 'image_utime'") == 0);
  std::string bad = line;
  bad.replace(bad.find("2000000"), 7, "2e6x");
  const std::string bad_number =
      writeFile("tether_walk_stops_bad2.csv", header + "\n" + bad + "\n");
  CHECK(error(bad_number).find("line 2: column 'utime' is '2e6x', expected a number") !=
        std::string::npos);
  const std::string short_line =
      writeFile("tether_walk_stops_bad3.csv", header + "\n" + line + "\n1,2,3\n");
  CHECK(error(short_line).find("line 3: 3 cells") != std::string::npos);
  CHECK(error((fs::temp_directory_path() / "tether_no_such_stops.csv").string())
            .find("cannot open") == 0);
}

TEST_CASE("stops are judged against the true track at their time", "[session][walk_stops]") {
  // The explorer drives along x at 0.1 m/s for 10 s; stops at 2 s, 5 s and 10 s.
  SessionLog log;
  for (int k = 0; k <= 100; ++k)
    log.truth_explorer.push_back({k * 100000, Pose2(0.01 * k, 0.0, 0.0)});
  auto row = [](int step, double t_s, const Pose2& fused, const Pose2& odo,
                std::optional<Pose2> fix, const char* outcome) {
    WalkStopRow r;
    r.step = step;
    r.utime = static_cast<int64_t>(t_s * 1e6);
    r.fused = fused;
    r.odometry = odo;
    r.fix = fix;
    r.outcome = outcome;
    return r;
  };
  std::vector<WalkStopRow> rows = {
      row(1, 2.0, {0.23, 0.0, 0.0}, {0.2, 0.04, 0.0}, Pose2(0.21, 0.0, 0.0), "used"),
      row(2, 5.0, {0.5, 0.01, 0.0}, {0.5, 0.07, 0.0}, Pose2(0.9, 0.0, 0.0), "gated"),
      row(3, 10.0, {1.0, 0.02, 0.1}, {1.05, 0.0, 0.0}, std::nullopt, "no_image")};
  rows[2].reached = false;
  rows[1].views = 3;
  const LocalizationSummary s = summarizeLocalization(log, rows);
  CHECK(s.distance_m == Approx(1.0));
  CHECK(s.sim_s == Approx(10.0));
  REQUIRE(s.stops.size() == 3);
  CHECK(s.stops[0].distance_m == Approx(0.2));
  CHECK(s.stops[0].fused_error == Approx(0.03));
  CHECK(s.stops[1].odometry_error == Approx(0.07));
  CHECK(s.fused.mean == Approx((0.03 + 0.01 + 0.02) / 3));
  CHECK(s.fused.max == Approx(0.03));
  CHECK(s.fused.last == Approx(0.02));
  CHECK(s.odometry.max == Approx(0.07));
  CHECK(s.odometry.last == Approx(0.05));
  CHECK(s.fused_heading_deg.last == Approx(tether::common::rad2deg(0.1)));
  CHECK(s.fix_used.mean == Approx(0.01));
  CHECK(s.fix_not_used.mean == Approx(0.4));
  CHECK(s.fixes.at("used") == 1);
  CHECK(s.fixes.at("gated") == 1);
  CHECK(s.fixes.at("no_image") == 1);
  CHECK(s.fixes.at("timed_out") == 0);
  CHECK(s.steps_blocked == 1);
  const nlohmann::json j = toJson(s);
  CHECK(j["mode"] == "single_robot");
  CHECK(j["stop_error"]["fused_cm"]["final"].get<double>() == Approx(2.0));
  CHECK(j["stop_error"]["odometry_cm"]["mean"].get<double>() ==
        Approx(100 * (0.04 + 0.07 + 0.05) / 3));
  CHECK(j["steps"]["done"] == 3);
  CHECK(j["stops"].size() == 3);
  CHECK(j["views"]["total"] == 5);
  CHECK(j["views"]["stops_looked_again"] == 1);
  CHECK(j["stops"][1]["views"] == 3);

  SessionLog no_truth;
  CHECK_THROWS_AS(summarizeLocalization(no_truth, rows), std::runtime_error);
}
