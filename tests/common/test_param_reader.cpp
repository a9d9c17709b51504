#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "common/param_reader.h"

using tether::common::ParamError;
using tether::common::ParamReader;

namespace {
std::string writeTemp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}
struct LaserParams {
  int beams = 4096;
  double range_max = 12.0;
  bool enabled = true;
};
void load(ParamReader& r, LaserParams& p) {
  ParamReader& laser = r.child("laser");
  laser.read("beams", p.beams, 1, 100000);
  laser.read("range_max", p.range_max, 0.1, 100.0);
  laser.read("enabled", p.enabled);
  r.finish();
}
}  // namespace

TEST_CASE("parameters load with defaults kept for absent keys", "[params]") {
  const std::string f = writeTemp("tether_params_ok.yaml", "laser:\n  beams: 720\n");
  ParamReader r = ParamReader::fromFile(f);
  LaserParams p;
  load(r, p);
  CHECK(p.beams == 720);
  CHECK(p.range_max == 12.0);
}

TEST_CASE("a bad parameter file names the file, the key and the value", "[params]") {
  LaserParams p;
  SECTION("out of range") {
    const std::string f = writeTemp("tether_params_range.yaml", "laser:\n  beams: -3\n");
    ParamReader r = ParamReader::fromFile(f);
    REQUIRE_THROWS_AS(load(r, p), ParamError);
    try {
      ParamReader r2 = ParamReader::fromFile(f);
      load(r2, p);
    } catch (const ParamError& e) {
      const std::string msg = e.what();
      CHECK_THAT(msg, Catch::Contains(f));
      CHECK_THAT(msg, Catch::Contains("laser.beams"));
      CHECK_THAT(msg, Catch::Contains("-3"));
    }
  }
  SECTION("wrong type") {
    const std::string f = writeTemp("tether_params_type.yaml", "laser:\n  range_max: far\n");
    ParamReader r = ParamReader::fromFile(f);
    CHECK_THROWS_WITH(load(r, p), Catch::Contains("laser.range_max") && Catch::Contains("far"));
  }
  SECTION("unknown key") {
    const std::string f = writeTemp("tether_params_unknown.yaml", "laser:\n  beems: 10\n");
    ParamReader r = ParamReader::fromFile(f);
    CHECK_THROWS_WITH(load(r, p), Catch::Contains("laser.beems") && Catch::Contains(f));
  }
  SECTION("not YAML") {
    const std::string f = writeTemp("tether_params_bad.yaml", "laser: [1, 2\n");
    CHECK_THROWS_WITH(ParamReader::fromFile(f), Catch::Contains(f));
  }
  SECTION("missing file") {
    CHECK_THROWS_WITH(ParamReader::fromFile("/nonexistent/x.yaml"),
                      Catch::Contains("/nonexistent/x.yaml"));
  }
}

TEST_CASE("lists of mappings are read element by element", "[params]") {
  ParamReader r = ParamReader::fromString("walls:\n  - {x: 1}\n  - {x: 2, y: 3}\n", "inline");
  auto walls = r.list("walls");
  REQUIRE(walls.size() == 2);
  double x = 0;
  walls[0]->read("x", x);
  CHECK(x == 1.0);
  walls[1]->read("x", x);
  CHECK(x == 2.0);
  CHECK_THROWS_WITH(r.finish(), Catch::Contains("walls[1].y"));
}

TEST_CASE("a key that is a list or a mapping is a parameter error, not a YAML exception",
          "[params]") {
  for (const char* text : {"? [a, b]\n: 1\n", "laser:\n  ? {beams: 2}\n  : 1\n"}) {
    ParamReader r = ParamReader::fromString(text, "odd.yaml");
    LaserParams p;
    CHECK_THROWS_AS(load(r, p), ParamError);
    ParamReader again = ParamReader::fromString(text, "odd.yaml");
    CHECK_THROWS_WITH(load(again, p),
                      Catch::Contains("odd.yaml") && Catch::Contains("list or mapping"));
  }
}
