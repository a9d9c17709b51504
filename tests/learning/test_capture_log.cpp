#include <catch2/catch.hpp>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <vector>

#include "common/image_codec.h"
#include "learning/capture_log_reader.h"
#include "tether/capture_t.hpp"

using namespace tether::landmarks;
using namespace tether::learning;

namespace {

void writeEvent(lcm::LogFile& log, const std::string& channel, const std::vector<uint8_t>& data,
                int64_t t) {
  lcm::LogEvent ev;
  ev.eventnum = 0;
  ev.timestamp = t;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(data.size());
  ev.data = const_cast<uint8_t*>(data.data());
  REQUIRE(log.writeEvent(&ev) == 0);
}

std::vector<uint8_t> capture(int id, double x, int heading) {
  tether::capture_t c{};
  c.utime = 1000 * id;
  c.capture_id = id;
  c.heading_id = heading;
  cv::Mat img(24, 32, CV_8UC1, cv::Scalar(10 * id));
  c.image = tether::common::encodeImage(img, tether::image_t::PNG, c.utime, {277, 277, 15.5, 11.5});
  c.fused_pose.x = x;
  c.fused_pose.y = 2.0;
  c.fused_pose.theta = 0.1;
  c.odometry_pose.x = x + 0.3;  // must not be the pose learned from
  std::vector<uint8_t> buf(c.getEncodedSize());
  c.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

}  // namespace

TEST_CASE("CAPTURE events of an LCM log become training images", "[capture_log]") {
  const auto file =
      std::filesystem::temp_directory_path() / "tether_test_landmarks_captures.lcmlog";
  {
    lcm::LogFile log(file.string(), "w");
    REQUIRE(log.good());
    writeEvent(log, "CAPTURE", capture(1, 1.5, 0), 1);
    writeEvent(log, "EXPLORER_POSE", {1, 2, 3}, 2);     // another channel: ignored
    writeEvent(log, "CAPTURE", {9, 9, 9, 9, 9, 9}, 3);  // garbage: counted, skipped
    writeEvent(log, "CAPTURE", capture(2, 1.7, 3), 4);
  }
  CaptureLogStats st;
  const TrainingSet s = loadCaptureLog(file.string(), "CAPTURE", &st);
  REQUIRE(s.images.size() == 2);
  CHECK(st.events == 3);
  CHECK(st.bad == 1);
  CHECK_THAT(st.first_error, Catch::Contains("event"));
  CHECK(s.images[0].pose.x == 1.5);
  CHECK(s.images[1].pose.x == 1.7);  // the fused pose
  CHECK(s.images[1].heading_id == 3);
  CHECK(s.images[1].utime == 2000);
  CHECK(s.images[1].image.at<uint8_t>(5, 5) == 20);
  CHECK(s.camera.fx == 277);
  CHECK(s.camera.width == 32);
  CHECK_THROWS_WITH(loadCaptureLog(file.string(), "OTHER_CAPTURE", nullptr),
                    Catch::Contains("no usable OTHER_CAPTURE event"));
  std::filesystem::remove(file);
}
