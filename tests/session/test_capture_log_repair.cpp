// A complete record: the captures of the index that the log misses are appended from the
// capture store, and tether-learn's readers then read the same images from the log as from the
// directory.
#include <catch2/catch.hpp>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <opencv2/core.hpp>
#include <set>

#include "common/image_codec.h"
#include "common/lcm_convert.h"
#include "explorer_robot/capture_store.h"
#include "learning/capture_log_reader.h"
#include "learning/training_set.h"
#include "session/capture_log_repair.h"
#include "session/session_log.h"
#include "tether/capture_t.hpp"

namespace fs = std::filesystem;
using tether::explorer_robot::CaptureRecord;
using tether::explorer_robot::CaptureStore;

namespace {

void writeEvent(lcm::LogFile& log, const std::string& channel, std::vector<uint8_t> data,
                int64_t t) {
  lcm::LogEvent ev;
  ev.eventnum = 0;
  ev.timestamp = t;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(data.size());
  ev.data = data.data();
  REQUIRE(log.writeEvent(&ev) == 0);
}

template <typename Msg>
std::vector<uint8_t> encoded(const Msg& m) {
  std::vector<uint8_t> buf(m.getEncodedSize());
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

// A session as the explorer leaves it: n captures in the store, each image as the camera sent
// it (JPEG) in a CAPTURE event of the log, except the events of `dropped`.
std::string makeSession(const std::string& name, int n, const std::set<int>& dropped) {
  const std::string dir = (fs::temp_directory_path() / name).string();
  fs::remove_all(dir);
  CaptureStore store(dir);
  lcm::LogFile log((fs::path(dir) / "session.lcmlog").string(), "w");
  cv::RNG rng(5);
  for (int i = 0; i < n; ++i) {
    cv::Mat img(48, 64, CV_8UC1);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    const int64_t t = 1000000 * (i + 1);
    tether::capture_t c{};
    c.image = tether::common::encodeImage(img, tether::image_t::JPEG, t, {60, 60, 31.5, 23.5}, 0.0,
                                          i + 10);
    CaptureRecord r;
    r.utime = t;
    r.leg = 0;
    r.waypoint_id = i;
    r.heading_id = i % 2;
    r.fused = {0.1 * i, 1.0 + 0.01 * i, 0.3};
    r.fused_cov = Eigen::Matrix3d::Identity() * 1e-4;
    r.odometry = {0.1 * i + 0.05, 1.0, 0.31};
    r.tracker_valid = true;
    r.tracker = r.fused;
    r = store.append(r, tether::common::decodeImage(c.image));  // what the explorer stores
    c.utime = t;
    c.capture_id = r.capture_id;
    c.waypoint_id = r.waypoint_id;
    c.heading_id = r.heading_id;
    c.fused_pose = tether::common::toLcm(r.fused);
    tether::common::covToArray(r.fused_cov, c.fused_cov);
    c.odometry_pose = tether::common::toLcm(r.odometry);
    c.tracker_valid = true;
    c.tracker_pose = c.fused_pose;
    writeEvent(log, "OTHER", {1, 2, 3}, t);
    if (!dropped.count(i)) writeEvent(log, "CAPTURE", encoded(c), t + 10);
  }
  return dir;
}

}  // namespace

TEST_CASE("captures the log misses are appended from the capture store", "[session][log]") {
  const std::string dir = makeSession("tether_log_repair", 12, {0, 5, 6, 11});
  const std::string log = (fs::path(dir) / "session.lcmlog").string();
  const auto before = tether::session::checkCaptureLog(log, dir);
  CHECK(before.captures == 12);
  CHECK(before.in_log == 8);
  CHECK(before.missing == 4);
  CHECK(before.missing_ids == std::vector<int64_t>{0, 5, 6, 11});
  CHECK(before.duplicate_events == 0);

  const auto repaired = tether::session::completeCaptureLog(log, dir);
  CHECK(repaired.missing == 4);  // what was missing before the repair
  const auto after = tether::session::checkCaptureLog(log, dir);
  CHECK(after.in_log == 12);
  CHECK(after.missing == 0);
  CHECK(after.duplicate_events == 0);
  // Idempotent: a second repair finds nothing to append.
  CHECK(tether::session::completeCaptureLog(log, dir).missing == 0);
  CHECK(tether::session::checkCaptureLog(log, dir).duplicate_events == 0);
  // The log stays in time order and every other event is kept.
  const auto s = tether::session::readSessionLog(log);
  CHECK(s.events_by_channel.at("OTHER") == 12);
  CHECK(s.events_by_channel.at("CAPTURE") == 12);
  CHECK(s.bad_events == 0);
  lcm::LogFile in(log, "r");
  int64_t last = 0;
  bool ordered = true;
  while (const lcm::LogEvent* ev = in.readNextEvent()) {
    ordered = ordered && ev->timestamp >= last;
    last = ev->timestamp;
  }
  CHECK(ordered);
}

TEST_CASE("after the repair tether-learn reads the same images from the log and the directory",
          "[session][log]") {
  const std::string dir = makeSession("tether_log_repair_learn", 10, {2, 3, 9});
  const std::string log = (fs::path(dir) / "session.lcmlog").string();
  tether::session::completeCaptureLog(log, dir);
  const auto from_log = tether::learning::loadCaptureLog(log, "CAPTURE", nullptr);
  const auto from_dir = tether::learning::loadSessionDir(dir);
  REQUIRE(from_log.images.size() == 10);
  REQUIRE(from_dir.images.size() == 10);
  // In the same order too (the learner's bootstrap choice goes by index).
  for (std::size_t i = 0; i < 10; ++i) CHECK(from_log.images[i].utime == from_dir.images[i].utime);
  std::map<int64_t, const tether::learning::TrainingImage*> by_time;
  for (const auto& ti : from_dir.images) by_time[ti.utime] = &ti;
  for (const auto& ti : from_log.images) {
    INFO(ti.source);
    REQUIRE(by_time.count(ti.utime));
    const auto& d = *by_time.at(ti.utime);
    REQUIRE(ti.image.size() == d.image.size());
    CHECK(cv::countNonZero(ti.image != d.image) == 0);  // pixel for pixel
    CHECK(ti.pose.x == Approx(d.pose.x).margin(1e-9));
    CHECK(ti.pose.y == Approx(d.pose.y).margin(1e-9));
    CHECK(ti.pose.theta == Approx(d.pose.theta).margin(1e-9));
    CHECK(ti.heading_id == d.heading_id);
    by_time.erase(ti.utime);
  }
  CHECK(by_time.empty());
  CHECK(from_log.camera.fx == 60.0);  // the log's camera, for the learner's intrinsics
}
