#include <catch2/catch.hpp>
#include <filesystem>

#include "floor_fixture.h"
#include "planner/plan_json.h"

using namespace tether;

TEST_CASE("plan JSON round trip", "[planner][json]") {
  const auto m = testing::twoRooms();
  planner::CoverageParams p;
  p.headings = 4;
  const auto plan = planner::planCoverage(m, p);
  const std::string path = std::string(TETHER_BINARY_DIR) + "/test_plan_roundtrip.json";
  planner::savePlan(plan, path);
  const auto back = planner::loadPlan(path);
  REQUIRE(back.legs.size() == plan.legs.size());
  CHECK(back.world == "fixture");
  CHECK(back.numWaypoints() == plan.numWaypoints());
  CHECK(back.numCaptures() == plan.numCaptures());
  CHECK(back.dropped.size() == plan.dropped.size());
  CHECK(back.legs[1].base_station.x == Approx(4.1));
  CHECK(back.legs[1].waypoints[3].position.y() == plan.legs[1].waypoints[3].position.y());
  CHECK(back.legs[1].waypoints[3].leg == 1);
  std::filesystem::remove(path);
}

TEST_CASE("malformed plan JSON names the field", "[planner][json]") {
  nlohmann::json j = planner::planToJson(planner::planCoverage(testing::twoRooms(), {}));
  j["legs"][0]["waypoints"][2]["x"] = "left";
  CHECK_THROWS_WITH(
      planner::planFromJson(j, "p.json"),
      Catch::Contains("p.json.legs[0].waypoints[2].x") && Catch::Contains("\"left\""));
  j["format"] = "other";
  CHECK_THROWS_WITH(planner::planFromJson(j, "p.json"), Catch::Contains("format"));
  CHECK_THROWS_WITH(planner::loadPlan("/nonexistent/plan.json"), Catch::Contains("cannot open"));
}
