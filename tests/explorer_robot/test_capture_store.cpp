#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <csignal>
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

namespace {
// Lines of the index and the files of DIR/captures (the index among them).
std::pair<int, int> indexLinesAndFiles(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "captures" / "index.csv");
  int lines = 0, files = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "captures"))
    files += e.is_regular_file();
  return {lines, files};
}
}  // namespace

TEST_CASE("a capture that would eat into the reserve is refused whole", "[capture_store][disk]") {
  const std::string dir = freshDir("tether_capture_store_reserve");
  cv::Mat img(24, 32, CV_8UC1, cv::Scalar(77));
  {
    CaptureStore s(dir);
    s.append(record(0, 0), img);
  }
  const auto before = indexLinesAndFiles(dir);
  {
    // More than any disk holds: every capture is refused.
    CaptureStore s(dir, uint64_t{1} << 62);
    CHECK_THROWS_AS(s.append(record(1, 0), img), StorageFull);
    CHECK_THROWS_WITH(s.append(record(1, 0), img), Catch::Contains("MB free"));
    CHECK(s.size() == 1);
    CHECK_FALSE(s.has(1, 0));
  }
  CHECK(indexLinesAndFiles(dir) == before);  // header + 1 line; index + 1 image
  // Once there is room the session resumes from the same index.
  CaptureStore s(dir);
  CHECK(s.size() == 1);
  s.append(record(1, 0), img);
  CHECK(s.size() == 2);
}

TEST_CASE("a write that fails for want of space leaves no image and no torn index line",
          "[capture_store][disk]") {
  const std::string dir = freshDir("tether_capture_store_fsize");
  cv::Mat small(24, 32, CV_8UC1, cv::Scalar(77));
  cv::Mat big(240, 320, CV_8UC1);
  cv::randu(big, 0, 255);  // noise: its PNG is about 77 kB
  { CaptureStore(dir).append(record(0, 0), small); }
  const auto before = indexLinesAndFiles(dir);
  // In a child: files may not grow beyond 20 kB (writes then fail with EFBIG, as with ENOSPC).
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{20000, 20000};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    int code = 1;
    try {
      CaptureStore(dir).append(record(1, 0), big);
    } catch (const StorageFull&) {
      code = 0;
    } catch (...) {
      code = 2;
    }
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);  // StorageFull, not another error
  CHECK(indexLinesAndFiles(dir) == before);
  CaptureStore s(dir);
  CHECK(s.size() == 1);
  CHECK_FALSE(s.has(1, 0));
}
