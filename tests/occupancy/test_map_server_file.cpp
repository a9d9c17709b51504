// Floor plans in the map-server format: round trip, the format's modes, and bad input.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "occupancy/map_server_file.h"
#include "sim/floor_plan_export.h"

using namespace tether;
namespace fs = std::filesystem;

namespace {

std::string tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tether_test_map_server_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

void writeText(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace

TEST_CASE("a world's floor plan round-trips through the map-server format", "[occupancy][file]") {
  const sim::World world = sim::loadWorld("two_rooms");
  const common::OccupancyGrid g = sim::worldFloorPlan(world, 0.05);
  // Both rooms are free floor, joined through the doorway; walls are occupied.
  CHECK(g.freeAt({2.0, 2.0}));
  CHECK(g.freeAt({6.0, 2.0}));
  CHECK(g.freeAt({4.0, 2.0}));
  CHECK(g.occupiedAt({4.0, 0.7}));
  CHECK(g.occupiedAt({3.3, 0.4}));  // inside a box
  CHECK_FALSE(g.freeAt({-0.5, 2.0}));
  const std::string dir = tempDir("roundtrip");
  const std::string yaml = occupancy::saveMapServerFile(g, dir, "two_rooms");
  const common::OccupancyGrid back = occupancy::loadMapServerFile(yaml);
  REQUIRE(back.width == g.width);
  REQUIRE(back.height == g.height);
  CHECK(back.resolution == Approx(g.resolution));
  CHECK(back.origin.x() == Approx(g.origin.x()));
  CHECK(back.origin.y() == Approx(g.origin.y()));
  int differ = 0;
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i)
      differ += g.freeCell(i, j) != back.freeCell(i, j) ||
                g.occupiedCell(i, j) != back.occupiedCell(i, j);
  CHECK(differ == 0);
}

TEST_CASE("map-server images: negate, the thresholds and the modes", "[occupancy][file]") {
  const std::string dir = tempDir("modes");
  // Three columns: black, mid grey, white; the top image row is the largest y.
  cv::Mat img(2, 3, CV_8UC1);
  img.at<uint8_t>(0, 0) = 0;
  img.at<uint8_t>(0, 1) = 128;
  img.at<uint8_t>(0, 2) = 255;
  img.row(0).copyTo(img.row(1));
  img.at<uint8_t>(0, 0) = 254;  // top-left: white-ish
  REQUIRE(cv::imwrite(dir + "/m.png", img));
  const std::string header =
      "image: m.png\nresolution: 0.1\norigin: [1.0, 2.0, 0.0]\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n";
  writeText(fs::path(dir) / "plain.yaml", header + "negate: 0\n");
  auto g = occupancy::loadMapServerFile(dir + "/plain.yaml");
  CHECK(g.origin.x() == Approx(1.0));
  CHECK(g.occupiedCell(0, 0));  // bottom row, black
  CHECK(g.freeCell(0, 1));      // top row, white-ish
  CHECK(g.unknownCell(1, 0));   // grey: trinary unknown
  CHECK(g.freeCell(2, 0));
  writeText(fs::path(dir) / "neg.yaml", header + "negate: 1\n");
  g = occupancy::loadMapServerFile(dir + "/neg.yaml");
  CHECK(g.freeCell(0, 0));
  CHECK(g.occupiedCell(2, 0));
  writeText(fs::path(dir) / "scale.yaml", header + "mode: scale\n");
  g = occupancy::loadMapServerFile(dir + "/scale.yaml");
  CHECK(g.at(1, 0) > 0);
  CHECK(g.at(1, 0) < 100);
}

TEST_CASE("a bad floor plan is refused naming the file, the key and the value",
          "[occupancy][file]") {
  const std::string dir = tempDir("bad");
  cv::Mat img(4, 4, CV_8UC1, cv::Scalar(254));
  REQUIRE(cv::imwrite(dir + "/m.pgm", img));
  const std::string good =
      "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n";
  auto load = [&](const std::string& name, const std::string& text) {
    writeText(fs::path(dir) / name, text);
    return occupancy::loadMapServerFile((fs::path(dir) / name).string());
  };
  CHECK_NOTHROW(load("good.yaml", good));
  using Catch::Contains;
  CHECK_THROWS_WITH(load("res.yaml",
                         "image: m.pgm\nresolution: -1\norigin: [0, 0, 0]\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                    Contains("res.yaml") && Contains("resolution"));
  CHECK_THROWS_WITH(load("key.yaml", good + "colour: red\n"), Contains("unknown key 'colour'"));
  CHECK_THROWS_WITH(load("yaw.yaml",
                         "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0.5]\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                    Contains("origin") && Contains("yaw"));
  CHECK_THROWS_WITH(load("thr.yaml",
                         "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
                         "occupied_thresh: 0.1\nfree_thresh: 0.5\n"),
                    Contains("free_thresh"));
  CHECK_THROWS_WITH(load("img.yaml",
                         "image: none.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                    Contains("none.pgm"));
  CHECK_THROWS_WITH(load("miss.yaml",
                         "image: m.pgm\norigin: [0, 0, 0]\n"
                         "occupied_thresh: 0.65\nfree_thresh: 0.196\n"),
                    Contains("'resolution' is required"));
  CHECK_THROWS_WITH(load("mode.yaml", good + "mode: fancy\n"), Contains("'fancy'"));
  CHECK_THROWS_WITH(load("listkey.yaml", "? [image]\n: m.pgm\n" + good),
                    Contains("listkey.yaml") && Contains("list or mapping"));
  CHECK_THROWS_WITH(occupancy::loadMapServerFile(dir + "/absent.yaml"), Contains("absent.yaml"));
}
