#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "common/angle.h"
#include "learning/training_set.h"

using namespace tether::landmarks;
using namespace tether::learning;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tether_test_landmarks_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void writeImage(const fs::path& p, int value) {
  cv::imwrite(p.string(), cv::Mat(24, 32, CV_8UC1, cv::Scalar(value)));
}

}  // namespace

TEST_CASE("an image folder with poses.csv loads", "[training_set]") {
  const fs::path d = freshDir("images");
  writeImage(d / "a.png", 10);
  writeImage(d / "b.png", 20);
  std::ofstream(d / "poses.csv") << "file,x,y,theta,heading_id\na.png,1.0,2.0,0.1,0\n"
                                    "b.png, 1.5 ,2.5,-3.0,2\r\n";
  const TrainingSet s = loadImagesDir(d.string());
  REQUIRE(s.images.size() == 2);
  CHECK(s.images[0].pose.x == 1.0);
  CHECK(s.images[1].pose.y == 2.5);
  CHECK(s.images[1].heading_id == 2);
  CHECK(s.images[1].image.at<uint8_t>(3, 3) == 20);
  CHECK_FALSE(s.camera.valid());
  fs::remove_all(d);
}

TEST_CASE("bad training tables are rejected naming file, line and field", "[training_set]") {
  const fs::path d = freshDir("bad");
  writeImage(d / "a.png", 10);
  SECTION("not a number") {
    std::ofstream(d / "poses.csv") << "file,x,y,theta\na.png,1.0,zwei,0.1\n";
    CHECK_THROWS_WITH(loadImagesDir(d.string()), Catch::Contains("line 2") &&
                                                     Catch::Contains("'y'") &&
                                                     Catch::Contains("zwei"));
  }
  SECTION("missing column") {
    std::ofstream(d / "poses.csv") << "file,x,y\na.png,1.0,2.0\n";
    CHECK_THROWS_WITH(loadImagesDir(d.string()), Catch::Contains("lacks column 'theta'"));
  }
  SECTION("missing image") {
    std::ofstream(d / "poses.csv") << "file,x,y,theta\nnone.png,1.0,2.0,0\n";
    CHECK_THROWS_WITH(loadImagesDir(d.string()), Catch::Contains("does not exist"));
  }
  SECTION("wrong field count") {
    std::ofstream(d / "poses.csv") << "file,x,y,theta\na.png,1.0,2.0\n";
    CHECK_THROWS_WITH(loadImagesDir(d.string()), Catch::Contains("3 fields, header has 4"));
  }
  fs::remove_all(d);
}

TEST_CASE("a session directory's capture index loads", "[training_set]") {
  const fs::path d = freshDir("session");
  fs::create_directories(d / "captures");
  writeImage(d / "captures" / "c0.png", 50);
  writeImage(d / "captures" / "c1.png", 60);
  std::ofstream(d / "captures" / "index.csv")
      << "capture_id,utime,leg,waypoint_id,heading_id,file,x,y,theta,cov_xx,cov_xy,cov_xt,cov_yy,"
         "cov_yt,cov_tt,odom_x,odom_y,odom_theta,tracker_valid,tracker_x,tracker_y,tracker_theta\n"
         "0,1000,0,0,1,c0.png,1,2,1.57,0,0,0,0,0,0,1.1,2,1.5,1,1,2,1.57\n"
         "1,2000,0,1,1,c1.png,1.2,2,1.56,0,0,0,0,0,0,1.3,2,1.5,0,0,0,0\n";
  const TrainingSet s = loadSessionDir(d.string());
  REQUIRE(s.images.size() == 2);
  CHECK(s.images[1].utime == 2000);
  CHECK(s.images[1].pose.x == 1.2);  // the fused pose, not odometry
  CHECK(s.images[0].heading_id == 1);
  fs::remove_all(d);
}

TEST_CASE("captures are grouped by viewing direction", "[training_set]") {
  using tether::common::deg2rad;
  std::vector<TrainingImage> v(6);
  const double th[] = {0.02, -0.03, deg2rad(91), deg2rad(178), deg2rad(-179), deg2rad(-88)};
  for (int i = 0; i < 6; ++i) v[i].pose.theta = th[i];
  auto g = groupByHeading(v, 4);  // no heading ids: nearest world heading
  REQUIRE(g.size() == 4);
  CHECK(g[0].members == std::vector<int>{0, 1});
  CHECK(g[2].members == std::vector<int>{3, 4});
  CHECK(std::abs(tether::common::angleDiff(g[2].reference_theta, deg2rad(179.5))) < 1e-9);
  CHECK(g[3].heading_id == 3);
  // With ids that each look one way, the ids decide (here: a custom split of one direction).
  std::vector<TrainingImage> w(4);
  for (int i = 0; i < 4; ++i) {
    w[i].pose.theta = deg2rad(90 + i);
    w[i].heading_id = i % 2;
  }
  g = groupByHeading(w, 4);
  REQUIRE(g.size() == 2);
  CHECK(g[1].members == std::vector<int>{1, 3});
  // Ids that mix directions (one "forward" capture per waypoint) do not: world headings decide.
  for (int i = 0; i < 6; ++i) v[i].heading_id = 0;
  g = groupByHeading(v, 4);
  REQUIRE(g.size() == 4);
  CHECK(g[2].members == std::vector<int>{3, 4});
}
