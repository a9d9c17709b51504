#include <catch2/catch.hpp>
#include <string>

#include "common/param_reader.h"
#include "sim/world.h"

using tether::common::ParamError;
using namespace tether::sim;

namespace {

// A valid minimal world; tests break one thing at a time.
const char* kGood = R"(
walls:
  - {a: [0, 0], b: [3, 0], texture: fruits.jpg}
  - {a: [3, 0], b: [3, 3]}
  - {a: [3, 3], b: [0, 3], posters: [{at: 0.5, texture: baboon.jpg}]}
  - {a: [0, 3], b: [0, 0]}
boxes:
  - {center: [2.5, 2.5], size: [0.4, 0.4]}
rooms:
  - {name: r, polygon: [[0, 0], [3, 0], [3, 3], [0, 3]], base_station: [1, 1, 0]}
base: {start: [1, 1, 0]}
explorer: {start: [2, 1, 90]}
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  REQUIRE(p != std::string::npos);
  return s.replace(p, from.size(), to);
}

void requireError(const std::string& yaml, const std::vector<std::string>& parts) {
  try {
    worldFromYaml(yaml, "bad_world.yaml");
    FAIL("no error for a bad world");
  } catch (const ParamError& e) {
    const std::string msg = e.what();
    INFO(msg);
    CHECK(msg.find("bad_world.yaml") != std::string::npos);
    for (const auto& p : parts) CHECK(msg.find(p) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("a valid world loads with its segments, textures and poses", "[sim][world]") {
  const World w = worldFromYaml(kGood, "good.yaml");
  CHECK(w.name == "good");
  CHECK(w.walls.size() == 4u);
  CHECK(w.blockingSegments().size() == 8u);
  CHECK(w.explorer_start.theta == Approx(1.5707963).epsilon(1e-6));
  REQUIRE(w.textures);
  CHECK(w.textures->find("fruits.jpg") != nullptr);
  CHECK(w.textures->find("baboon.jpg") != nullptr);
  CHECK(w.roomAt({1.5, 1.5}) == 0);
  CHECK(w.roomAt({4, 1}) == -1);
  CHECK(w.clearance({1.5, 1.0}) == Approx(1.0));
  CHECK_FALSE(w.lineOfSight({2.0, 2.5}, {2.9, 2.5}));  // through the box
  CHECK(w.lineOfSight({0.5, 0.5}, {2.5, 0.5}));
}

TEST_CASE("the shipped worlds load and are listed", "[sim][world]") {
  const auto names = worldNames();
  for (const char* n : {"hall", "lab", "open_lab", "tiny", "two_rooms"}) {
    CHECK(std::find(names.begin(), names.end(), n) != names.end());
  }
  for (const auto& n : names) {
    INFO(n);
    const World w = loadWorld(n);
    CHECK(w.name == n);
    CHECK(!w.rooms.empty());
    CHECK(w.walls.size() >= 4u);
  }
  const World two = loadWorld("two_rooms");
  REQUIRE(two.rooms.size() == 2u);
  CHECK(two.hazards.size() == 1u);
  CHECK(two.doorways.size() == 1u);
  CHECK(two.roomAt(two.rooms[1].base_station.translation()) == 1);
  CHECK((two.rooms[1].base_station.translation() - two.doorways[0].center).norm() < 0.3);
  // Many different pictures, not one tiled pattern.
  std::set<std::string> pictures;
  for (const auto& wall : two.walls) {
    if (!wall.texture.empty()) pictures.insert(wall.texture);
    for (const auto& p : wall.posters) pictures.insert(p.texture);
  }
  CHECK(pictures.size() >= 12u);
  const auto [lo, hi] = loadWorld("hall").bounds();
  CHECK((hi - lo).x() == Approx(15.0));
  const auto [llo, lhi] = loadWorld("lab").bounds();
  CHECK((lhi - llo).x() * (lhi - llo).y() == Approx(30.0));
}

TEST_CASE("bad world files give errors naming file, entry and problem", "[sim][world]") {
  requireError(replace(kGood, "base: {start", "bogus: 3\nbase: {start"), {"bogus", "not a known"});
  requireError(replace(kGood, "{a: [3, 0], b: [3, 3]}", "{a: [3, 0], b: [3, 3], colour: 2}"),
               {"walls[1].colour"});
  requireError(replace(kGood, "{a: [3, 0], b: [3, 3]}", "{a: [3, 0], b: [3, 0]}"),
               {"walls[1]", "zero-length"});
  requireError(replace(kGood, "fruits.jpg", "no_such_picture.jpg"),
               {"walls[0].texture", "no_such_picture.jpg", "does not exist"});
  requireError(replace(kGood, "baboon.jpg", "nope.png"),
               {"walls[2].posters[0].texture", "nope.png"});
  requireError(replace(kGood, "explorer: {start: [2, 1, 90]}", "explorer: {start: [2.9, 1, 90]}"),
               {"explorer.start", "overlaps a wall"});
  requireError(replace(kGood, "explorer: {start: [2, 1, 90]}", "explorer: {start: [2.5, 2.5, 0]}"),
               {"explorer.start", "inside a box"});
  requireError(replace(kGood, "base: {start: [1, 1, 0]}", "base: {start: [5, 1, 0]}"),
               {"base.start", "outside every room"});
  requireError(replace(kGood, "base_station: [1, 1, 0]", "base_station: [0.1, 1, 0]"),
               {"rooms[0].base_station", "overlaps"});
  requireError(
      replace(kGood, "[[0, 0], [3, 0], [3, 3], [0, 3]]", "[[0, 0], [0, 3], [3, 3], [3, 0]]"),
      {"rooms[0].polygon", "counter-clockwise"});
  requireError(replace(kGood, "a: [0, 0], b: [3, 0]", "a: [0, 0, 1], b: [3, 0]"),
               {"walls[0].a", "[x, y]"});
  requireError(replace(kGood, "base: {start: [1, 1, 0]}", ""), {"base.start", "required"});
}

TEST_CASE("loadWorld reports unknown world names with the shipped ones", "[sim][world]") {
  try {
    loadWorld("no_such_world");
    FAIL("expected an error");
  } catch (const ParamError& e) {
    const std::string msg = e.what();
    CHECK(msg.find("no_such_world.yaml") != std::string::npos);
    CHECK(msg.find("two_rooms") != std::string::npos);
  }
}
