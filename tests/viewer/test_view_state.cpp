#include <catch2/catch.hpp>
#include <cmath>

#include "common/image_codec.h"
#include "common/occupancy_grid_lcm.h"
#include "session_log_fixture.h"
#include "viewer/view_state.h"

using namespace tether::viewer;
using namespace tether::viewer::testing;

TEST_CASE("the base pose comes from the tracker, else the plan, else the truth",
          "[viewer][state]") {
  ViewState s;
  CHECK_FALSE(s.basePose().has_value());

  REQUIRE(s.apply(makeTruth(kT0, 0.0)));
  REQUIRE(s.basePose());
  CHECK(s.basePose()->source == "truth");
  CHECK(s.basePose()->pose.y == Approx(baseTruth().y));

  // Two legs; the current waypoint (index waypoints_done) is on leg 1.
  tether::plan_t plan = makePlan(kT0);
  plan.num_legs = 2;
  plan.base_stations.push_back(tether::pose2_t{7.0, 1.0, 0.5});
  plan.waypoints[kWaypointsDone].leg = 1;
  REQUIRE(s.apply(plan));
  CHECK(s.basePose()->source == "plan");
  CHECK(s.basePose()->pose.x == Approx(7.0));

  REQUIRE(s.apply(makeTracker(kT0 + 1, 0.0)));
  CHECK(s.basePose()->source == "tracker");
  CHECK(s.basePose()->pose.x == Approx(baseEstimate().x));
  CHECK(s.basePose()->cov(0, 0) == Approx(1e-3));

  // A lost target does not move the base: the last valid fix still holds.
  tether::tracker_t lost{};
  lost.utime = kT0 + 2;
  lost.method = tether::tracker_t::LASER;
  lost.valid = false;
  lost.reason = "no_target";
  lost.base_pose = tether::pose2_t{std::nan(""), 0, 0};  // undefined when not valid
  REQUIRE(s.apply(lost));
  CHECK(s.basePose()->source == "tracker");
  CHECK(s.basePose()->pose.x == Approx(baseEstimate().x));
  CHECK(s.trackerValidCount() == 1);
  CHECK(s.trackerInvalidReasons().at("no_target") == 1);
}

TEST_CASE("the drawn scan is the one the tracker used", "[viewer][state]") {
  ViewState s;
  CHECK(s.currentScan() == nullptr);
  for (int i = 1; i <= 3; ++i) REQUIRE(s.apply(makeScan(kT0 + i, 0.0)));
  bool matches = true;
  CHECK(s.currentScan(&matches)->utime == kT0 + 3);
  CHECK_FALSE(matches);
  REQUIRE(s.apply(makeTracker(kT0 + 2, 0.0)));
  CHECK(s.currentScan(&matches)->utime == kT0 + 2);
  CHECK(matches);
  REQUIRE(s.apply(makeTracker(kT0 + 9, 0.0)));  // its scan never arrived
  CHECK(s.currentScan(&matches)->utime == kT0 + 3);
  CHECK_FALSE(matches);
}

TEST_CASE("messages that cannot be drawn are counted, not applied", "[viewer][state]") {
  ViewState s;
  auto pose = makeExplorerPose(kT0, 0.5);
  pose.pose.x = std::nan("");
  std::string error;
  CHECK_FALSE(s.apply(pose, &error));
  CHECK_FALSE(error.empty());
  CHECK_FALSE(s.explorerPose().has_value());

  auto truth = makeTruth(kT0, 0.5);
  truth.num_robots = 3;  // disagrees with the arrays
  CHECK_FALSE(s.apply(truth));

  auto scan = makeScan(kT0, 0.5);
  scan.range_max = 100.0f;  // beyond what millimetres in 16 bits carry
  CHECK_FALSE(s.apply(scan));

  tether::image_t bad_png =
      tether::common::encodeImage(cv::Mat(8, 8, CV_8UC1, cv::Scalar(3)), tether::image_t::PNG, kT0);
  bad_png.data.resize(bad_png.data.size() / 2);
  bad_png.size = static_cast<int32_t>(bad_png.data.size());
  CHECK_FALSE(s.applyImage(Channel::kBaseCamera, bad_png));

  CHECK(s.badCount() == 4);
  CHECK(s.badCounts().at("EXPLORER_POSE") == 1);
  CHECK(s.badCounts().at("TRUTH") == 1);
  CHECK(s.badCounts().at("BASE_LASER") == 1);
  CHECK(s.badCounts().at("BASE_CAMERA") == 1);
  CHECK(s.lastError().find("BASE_CAMERA") == 0);
  CHECK(s.latestUtime() == -1);  // nothing was applied

  s.setExternalBad(5, "TRACKER: message could not be decoded");
  CHECK(s.badCount() == 9);
  s.reset();
  CHECK(s.badCount() == 9);  // counts describe the stream and survive a restart
}

TEST_CASE("a capture's image stands in until the explorer camera sends one", "[viewer][state]") {
  ViewState s;
  REQUIRE(s.apply(makeCapture(kT0)));
  REQUIRE(s.explorerCamera());
  CHECK(s.explorerCamera()->from_capture);
  CHECK(s.explorerCamera()->gray.cols == 32);
  REQUIRE(s.captures().size() == 1);
  CHECK(s.captures()[0].pose.x == Approx(capturePose().x));

  const auto live = tether::common::encodeImage(cv::Mat(48, 64, CV_8UC1, cv::Scalar(200)),
                                                tether::image_t::GRAY8, kT0 + 10);
  REQUIRE(s.applyImage(Channel::kExplorerCamera, live));
  REQUIRE(s.apply(makeCapture(kT0 + 20)));
  CHECK_FALSE(s.explorerCamera()->from_capture);
  CHECK(s.explorerCamera()->gray.cols == 64);
  CHECK(s.captures().size() == 2);
}

TEST_CASE("tracks are thinned and bounded", "[viewer][state]") {
  Track t(0.005, 1000);
  for (int i = 0; i < 1000; ++i) t.add({0.002 * i, 0.0});  // 2 mm steps
  CHECK(t.points().size() == 334);                         // every third point: 6 mm >= 5 mm
  Track small(0.0, 64);
  for (int i = 0; i < 1000; ++i) small.add({1.0 * i, 0.0});
  CHECK(small.points().size() <= 64);
  CHECK(small.points().size() >= 32);
  CHECK(small.points().front().x() == 0.0);
  CHECK(small.points().back().x() == 999.0);
  small.add({std::nan(""), 0.0});
  CHECK(small.points().back().x() == 999.0);
}

TEST_CASE("channel names map to the viewer's channels", "[viewer][state]") {
  CHECK(channelFromName("TRACKER") == Channel::kTracker);
  CHECK(channelFromName("BASE_CAMERA") == Channel::kBaseCamera);
  CHECK_FALSE(channelFromName("EXPLORER_CMD").has_value());
  CHECK(std::string(channelName(Channel::kVisualFix)) == "VISUAL_FIX");
}

TEST_CASE("the base's floor grid is kept, a malformed one refused", "[viewer][state]") {
  tether::viewer::ViewState s;
  tether::common::StationGrid g;
  g.utime = 5;
  g.grid =
      tether::common::OccupancyGrid(4, 3, 0.05, {1.0, 2.0}, tether::common::OccupancyGrid::kFree);
  g.grid.at(3, 2) = tether::common::OccupancyGrid::kOccupied;
  REQUIRE(s.apply(tether::common::toLcm(g)));
  REQUIRE(s.floorGrid());
  CHECK(s.floorGrid()->occupiedAt({1.0 + 3.5 * 0.05, 2.0 + 2.5 * 0.05}));
  auto bad = tether::common::toLcm(g);
  bad.num_cells = 5;
  std::string why;
  CHECK_FALSE(s.apply(bad, &why));
  CHECK(why.find("num_cells") != std::string::npos);
  CHECK(s.badCounts().at("FLOOR_MAP") == 1);
  CHECK(tether::viewer::channelFromName("FLOOR_MAP") == tether::viewer::Channel::kFloorMap);
}
