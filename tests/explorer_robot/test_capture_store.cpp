#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "explorer_robot/capture_store.h"

using namespace tether::explorer_robot;
namespace fs = std::filesystem;

namespace {
std::string freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  return d.string();
}
CaptureRecord record(int wp, int h) {
  CaptureRecord r;
  r.utime = 1000 + wp;
  r.waypoint_id = wp;
  r.heading_id = h;
  r.fused = {0.1 * wp, 0.2, 0.3};
  r.fused_cov = Eigen::Matrix3d::Identity() * 1e-4;
  r.fused_cov(0, 1) = r.fused_cov(1, 0) = 2e-5;
  r.odometry = {0.1 * wp + 0.05, 0.21, 0.31};
  r.tracker_valid = true;
  r.tracker = {0.1 * wp, 0.2, 0.3};
  return r;
}
}  // namespace

TEST_CASE("captures are stored and a reopened store resumes them", "[capture_store]") {
  const std::string dir = freshDir("tether_capture_store_resume");
  cv::Mat img(24, 32, CV_8UC1, cv::Scalar(77));
  {
    CaptureStore s(dir);
    s.append(record(0, 0), img);
    s.append(record(0, 1), img);
    s.append(record(1, 0), img);
    CHECK(s.size() == 3);
  }
  CaptureStore again(dir);
  CHECK(again.size() == 3);
  CHECK(again.has(0, 1));
  CHECK(again.has(1, 0));
  CHECK_FALSE(again.has(1, 1));
  CHECK(again.nextCaptureId() == 3);
  const CaptureRecord& r = again.records()[1];
  CHECK(r.heading_id == 1);
  CHECK(r.fused_cov(0, 1) == Approx(2e-5));
  CHECK(r.odometry.x == Approx(0.05));
  CHECK(fs::exists(fs::path(dir) / "captures" / r.file));
  const CaptureRecord added = again.append(record(1, 1), img);
  CHECK(added.capture_id == 3);
}

TEST_CASE("a torn last index line is dropped and the capture retaken", "[capture_store]") {
  const std::string dir = freshDir("tether_capture_store_torn");
  cv::Mat img(24, 32, CV_8UC1, cv::Scalar(1));
  {
    CaptureStore s(dir);
    s.append(record(0, 0), img);
  }
  {
    std::ofstream(fs::path(dir) / "captures" / "index.csv", std::ios::app)
        << "1,1001,0,1,0,x.png,0.1";
  }
  CaptureStore s(dir);
  CHECK(s.size() == 1);
  CHECK_FALSE(s.has(1, 0));
  s.append(record(1, 0), img);
  CaptureStore s2(dir);
  CHECK(s2.size() == 2);
}

TEST_CASE("a corrupt index line in the middle is an error naming file and line",
          "[capture_store]") {
  const std::string dir = freshDir("tether_capture_store_bad");
  cv::Mat img(24, 32, CV_8UC1, cv::Scalar(1));
  {
    CaptureStore s(dir);
    s.append(record(0, 0), img);
  }
  const fs::path idx = fs::path(dir) / "captures" / "index.csv";
  std::string text;
  {
    std::ifstream in(idx);
    std::getline(in, text);
  }
  { std::ofstream(idx, std::ios::trunc) << text << "\nnot,a,line\n"; }
  CHECK_THROWS_WITH(CaptureStore(dir), Catch::Contains("index.csv:2"));
}
