// tether-fuzz-seeds CORPUS_DIR SAMPLE_LOG: writes the binary seeds of the fuzz corpora (encoded
// messages, a small LCM log, images, a landmark map, a feature map, a camera calibration, a
// floor plan) with the project's own writers, from the first capture of a sample session log
// (logs/sample_tiny.lcmlog), so that each seed is what tether itself produces. The text seeds
// (YAML, CARMEN, MRCLAM) are kept as files in the corpus. Run again after a format changes.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "common/camera_calibration.h"
#include "common/image_codec.h"
#include "common/lcm_convert.h"
#include "common/occupancy_grid_lcm.h"
#include "common/relocation.h"
#include "common/status_message.h"
#include "features/feature_map_file.h"
#include "landmarks/map_file.h"
#include "occupancy/map_server_file.h"
#include "tests/fuzz/fuzz_input.h"
#include "tether/camera_request_t.hpp"
#include "tether/capture_t.hpp"
#include "tether/laser_scan_f32_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/odometry_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/range_bearing_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/truth_t.hpp"
#include "tether/velocity_cmd_t.hpp"
#include "tether/visual_fix_t.hpp"

namespace fs = std::filesystem;
using namespace tether;

namespace {

fs::path corpus;

void writeFile(const std::string& harness, const std::string& name, const void* data, size_t n) {
  fs::create_directories(corpus / harness);
  std::ofstream out(corpus / harness / name, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
  if (!out) throw std::runtime_error("cannot write " + (corpus / harness / name).string());
}

template <typename Msg>
std::vector<uint8_t> encoded(const Msg& m) {
  std::vector<uint8_t> b(m.getEncodedSize());
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

template <typename Msg>
void message(const std::string& name, const Msg& m) {
  const auto b = encoded(m);
  writeFile("lcm_messages", name + ".bin", b.data(), b.size());
}

// A small grey image: the first capture of the sample log, scaled down.
cv::Mat sampleImage(const std::string& log_path) {
  lcm::LogFile log(log_path, "r");
  if (!log.good()) throw std::runtime_error("cannot open " + log_path);
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    if (ev->channel != "CAPTURE") continue;
    capture_t c;
    if (c.decode(ev->data, 0, ev->datalen) != ev->datalen) continue;
    cv::Mat small;
    cv::resize(common::decodeImage(c.image), small, cv::Size(32, 24), 0, 0, cv::INTER_AREA);
    return small;
  }
  throw std::runtime_error(log_path + " holds no CAPTURE");
}

void imageSeeds(const cv::Mat& img) {
  const std::pair<int8_t, const char*> kinds[] = {
      {image_t::GRAY8, "gray8.bin"}, {image_t::PNG, "png.bin"}, {image_t::JPEG, "jpeg.bin"}};
  for (const auto& [e, name] : kinds) {
    const image_t m = common::encodeImage(img, e, 0);
    std::vector<uint8_t> b = {static_cast<uint8_t>(e), static_cast<uint8_t>(m.width & 0xff),
                              static_cast<uint8_t>(m.width >> 8),
                              static_cast<uint8_t>(m.height & 0xff),
                              static_cast<uint8_t>(m.height >> 8)};
    b.insert(b.end(), m.data.begin(), m.data.end());
    writeFile("image_codec", name, b.data(), b.size());
  }
}

const double kCov[9] = {1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-3};

capture_t captureMessage(const cv::Mat& img) {
  capture_t c{};
  c.utime = 2000000;
  c.capture_id = 3;
  c.leg = 0;
  c.waypoint_id = 1;
  c.heading_id = 2;
  c.image = common::encodeImage(img, image_t::PNG, c.utime, {30.0, 30.0, 15.5, 11.5}, 0.0, 7);
  c.fused_pose = common::toLcm({1.5, 1.0, 0.1});
  c.odometry_pose = common::toLcm({1.52, 1.01, 0.11});
  c.tracker_valid = true;
  c.tracker_pose = common::toLcm({1.49, 1.0, 0.1});
  std::copy(kCov, kCov + 9, c.fused_cov);
  std::copy(kCov, kCov + 9, c.tracker_cov);
  return c;
}

tracker_t trackerMessage() {
  tracker_t t{};
  t.utime = 1500000;
  t.method = tracker_t::LASER;
  t.valid = true;
  t.rho = 1.2;
  t.phi = 0.05;
  t.theta = -0.1;
  std::copy(kCov, kCov + 9, t.cov_rpt);
  t.quality = 0.9;
  t.base_pose = common::toLcm({0.4, 1.0, 0.0});
  std::copy(kCov, kCov + 9, t.base_cov);
  t.explorer_pose = common::toLcm({1.6, 1.06, -0.1});
  std::copy(kCov, kCov + 9, t.explorer_cov);
  t.used_beams = {100, 101, 102, 103};
  t.num_used = 4;
  return t;
}

pose_estimate_t poseMessage() {
  pose_estimate_t p{};
  p.utime = 1600000;
  p.pose = common::toLcm({1.6, 1.05, -0.1});
  std::copy(kCov, kCov + 9, p.cov);
  p.odometry_pose = common::toLcm({1.62, 1.04, -0.09});
  p.sources = pose_estimate_t::ODOMETRY | pose_estimate_t::TRACKER;
  p.updates_accepted = 12;
  return p;
}

truth_t truthMessage() {
  truth_t t{};
  t.utime = 1600000;
  t.num_robots = 2;
  t.names = {"base", "explorer"};
  t.poses = {common::toLcm({0.4, 1.0, 0.0}), common::toLcm({1.6, 1.05, -0.1})};
  return t;
}

plan_t planMessage() {
  plan_t p{};
  p.utime = 100000;
  p.world = "tiny";
  p.spacing = 0.5;
  p.num_legs = 1;
  p.base_stations = {common::toLcm({0.4, 1.0, 0.0})};
  waypoint_t w{};
  w.x = 1.5;
  w.y = 1.0;
  w.num_headings = 2;
  w.headings = {0.0, 1.5708};
  p.waypoints = {w, w};
  p.waypoints[1].x = 2.0;
  p.num_waypoints = 2;
  p.waypoints_done = 1;
  return p;
}

void messageSeeds(const cv::Mat& img) {
  laser_scan_t s{};
  s.utime = 1000000;
  s.angle_min = -1.5708f;
  s.angle_increment = 0.5236f;
  s.range_min = 0.02f;
  s.range_max = 30.0f;
  s.ranges_mm = {1200, 1300, 0, 2500, 2400, 3100, 1000};
  s.num_ranges = static_cast<int32_t>(s.ranges_mm.size());
  message("laser_scan", s);
  laser_scan_f32_t old{};  // as older logs hold it
  old.utime = s.utime;
  old.angle_min = s.angle_min;
  old.angle_increment = s.angle_increment;
  old.range_min = s.range_min;
  old.range_max = s.range_max;
  old.ranges = {1.2f, 1.3f, 0.0f, 2.5f, 2.4f, 3.1f, 1.0f};
  old.num_ranges = static_cast<int32_t>(old.ranges.size());
  message("laser_scan_f32", old);
  message("image_png", common::encodeImage(img, image_t::PNG, 1000000, {30, 30, 15.5, 11.5}));
  message("image_gray8", common::encodeImage(img, image_t::GRAY8, 1000000, {30, 30, 15.5, 11.5}));
  odometry_t o{};
  o.utime = 1000000;
  o.pose = common::toLcm({0.1, 0.02, 0.01});
  o.d_left = 0.01;
  o.d_right = 0.012;
  o.v = 0.2;
  o.omega = 0.05;
  o.distance = 0.1;
  message("odometry", o);
  velocity_cmd_t v{};
  v.utime = 1000000;
  v.v = 0.2;
  v.omega = -0.1;
  message("velocity_cmd", v);
  camera_request_t q{};
  q.utime = 1000000;
  q.request_id = 7;
  q.camera = "explorer";
  q.action = camera_request_t::PAN_AND_CAPTURE;
  q.pan = 0.5;
  message("camera_request", q);
  message("tracker", trackerMessage());
  message("pose_estimate", poseMessage());
  visual_fix_t f{};
  f.utime = 1000000;
  f.pose = common::toLcm({1.0, 2.0, 0.3});
  std::copy(kCov, kCov + 9, f.cov);
  f.accepted = true;
  message("visual_fix", f);
  message("status", common::makeStatus(1000000, "explorer", "mapping", "leg 1 of 2", 3, 19,
                                       {{"captures", 3}, {"tracker_invalid", 1}}));
  common::BaseAnnouncement a;
  a.utime = 1000000;
  a.state = common::BaseState::kTracking;
  a.pose = {0.4, 1.0, 0.0};
  a.area = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  a.next_station = 1;
  a.next_pose = {2.5, 1.0, 0.0};
  a.next_area = {{2, 0}, {4, 0}, {4, 2}};
  message("relocation_base", common::toLcm(a));
  common::ExplorerRequest r;
  r.utime = 1000000;
  r.kind = common::ExplorerRequest::Kind::kMoveTo;
  r.station = 1;
  r.pose = {2.5, 1.0, 0.0};
  message("relocation_explorer", common::toLcm(r));
  common::StationGrid g;
  g.utime = 1000000;
  g.grid = common::OccupancyGrid(6, 4, 0.1, {-0.3, -0.2});
  g.grid.at(1, 1) = 0;
  g.grid.at(2, 1) = 100;
  message("occupancy_grid", common::toLcm(g));
  message("capture", captureMessage(img));
  message("truth", truthMessage());
  message("plan", planMessage());
  range_bearing_t rb{};
  rb.utime = 1000000;
  rb.observer = "Robot1";
  rb.subject = 7;
  rb.range = 1.5;
  rb.bearing = 0.2;
  message("range_bearing", rb);
}

template <typename Msg>
void logEvent(lcm::LogFile& log, int64_t n, const std::string& channel, const Msg& m) {
  std::vector<uint8_t> b = encoded(m);
  lcm::LogEvent ev;
  ev.eventnum = n;
  ev.timestamp = 1000000 + n;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(b.size());
  ev.data = b.data();
  log.writeEvent(&ev);
}

void logSeed(const cv::Mat& img) {
  fs::create_directories(corpus / "lcm_log");
  const std::string path = (corpus / "lcm_log" / "session.lcmlog").string();
  lcm::LogFile log(path, "w");
  if (!log.good()) throw std::runtime_error("cannot write " + path);
  logEvent(log, 0, "TRUTH", truthMessage());
  logEvent(log, 1, "PLAN", planMessage());
  logEvent(log, 2, "TRACKER", trackerMessage());
  logEvent(log, 3, "EXPLORER_POSE", poseMessage());
  logEvent(log, 4, "CAPTURE", captureMessage(img));
  logEvent(log, 5, "STATUS",
           common::makeStatus(2000000, "sim", "running", "profile realistic", 2, 0, {}));
}

landmarks::LandmarkMap tinyMap(const cv::Mat& img) {
  landmarks::LandmarkMap map;
  map.camera = landmarks::CameraInfo::fromHfov(32, 24, 1.0);
  map.tracking.patch_half = 2;
  landmarks::HeadingMap h;
  h.heading_id = 0;
  h.bounds = {1.0, 2.0, 0.5, 1.5};
  h.training_images = 3;
  landmarks::LandmarkModel m;
  m.id = 0;
  Eigen::MatrixXd X(3, 2), W(3, 2);
  X << 1.0, 0.5, 1.5, 1.0, 2.0, 1.5;
  W << 2.0, -1.0, 0.5, 0.3, -1.0, 0.8;
  m.rbf = landmarks::RbfModel::fromParts(X, W, Eigen::Vector2d(16.0, 12.0), 0.5, 1e-3);
  m.observation_count = 3;
  m.prototype_uv = {16.0, 12.0};
  m.camera = map.camera;
  m.cv_covariance << 0.5, 0.1, 0.1, 0.7;
  landmarks::LandmarkTemplate t;
  t.x = 1.5;
  t.y = 1.0;
  t.uv = {16.0, 12.0};
  t.patch = img(cv::Rect(14, 10, 5, 5)).clone();
  m.templates.push_back(t);
  h.landmarks.push_back(m);
  map.headings.push_back(h);
  return map;
}

features::FeatureMap tinyFeatureMap() {
  features::FeatureMap m;
  m.camera = landmarks::CameraInfo::fromHfov(32, 24, 1.0);
  m.mount = {0.35, 0.0};
  m.training_images = 3;
  m.descriptors = cv::Mat(2, 128, CV_8U, cv::Scalar(7));
  m.points.push_back({Eigen::Vector3d(1.0, 2.0, 0.5), 0.1, 3, 0.4});
  m.points.push_back({Eigen::Vector3d(1.2, 2.1, 0.7), 0.2, 2, 0.6});
  return m;
}

void fileSeeds(const cv::Mat& img) {
  const auto map = landmarks::serializeMap(tinyMap(img));
  writeFile("map_file", "tiny.tlm", map.data(), map.size());
  landmarks::LandmarkMap calibrated = tinyMap(img);
  common::CameraCalibration cal;
  cal.width = 32;
  cal.height = 24;
  cal.intrinsics = {30.5, 30.2, 15.8, 11.4};
  cal.distortion = {-0.2, 0.05, 0.001, -0.001, 0.0};
  cal.rms_px = 0.3;
  cal.views = 12;
  cal.source = "fuzz seed";
  calibrated.calibration = cal;
  const auto map2 = landmarks::serializeMap(calibrated);
  writeFile("map_file", "tiny_calibrated.tlm", map2.data(), map2.size());
  const auto fmap = features::serializeFeatureMap(tinyFeatureMap());
  writeFile("feature_map_file", "tiny.tfm", fmap.data(), fmap.size());

  const std::string tmp =
      fs::temp_directory_path() / ("tether-fuzz-seeds-" + std::to_string(getpid()));
  fs::create_directories(tmp);
  common::saveCalibration(cal, tmp + "/camera.yaml");
  std::ifstream c(tmp + "/camera.yaml", std::ios::binary);
  const std::string cal_text((std::istreambuf_iterator<char>(c)), {});
  writeFile("camera_calibration", "camera.yaml", cal_text.data(), cal_text.size());

  common::OccupancyGrid grid(8, 6, 0.05, {-0.2, -0.15});
  for (int i = 0; i < 8; ++i) grid.at(i, 0) = 100;
  for (int j = 1; j < 5; ++j)
    for (int i = 1; i < 7; ++i) grid.at(i, j) = 0;
  const std::string yaml_path = occupancy::saveMapServerFile(grid, tmp, "floor");
  std::ifstream y(yaml_path, std::ios::binary), p(tmp + "/floor.pgm", std::ios::binary);
  const std::string floor = std::string((std::istreambuf_iterator<char>(y)), {}) +
                            fuzz::kPartSeparator +
                            std::string((std::istreambuf_iterator<char>(p)), {});
  writeFile("map_server", "floor.txt", floor.data(), floor.size());
  fs::remove_all(tmp);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: tether-fuzz-seeds CORPUS_DIR SAMPLE_LOG (e.g. tests/fuzz/corpus "
                 "logs/sample_tiny.lcmlog)\n";
    return 2;
  }
  try {
    corpus = argv[1];
    const cv::Mat img = sampleImage(argv[2]);
    imageSeeds(img);
    messageSeeds(img);
    logSeed(img);
    fileSeeds(img);
  } catch (const std::exception& e) {
    std::cerr << "tether-fuzz-seeds: " << e.what() << "\n";
    return 1;
  }
  std::cout << "seeds written under " << corpus << "\n";
  return 0;
}
