#include "session_log_fixture.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "common/angle.h"
#include "common/image_codec.h"
#include "common/laser_scan_lcm.h"
#include "common/lcm_convert.h"
#include "viewer/draw_style.h"

namespace tether::viewer::testing {

namespace fs = std::filesystem;
using common::Pose2;

Pose2 baseEstimate() { return {2.0, 4.0, 0.0}; }
Pose2 baseTruth() { return {2.0, 3.7, 0.0}; }
Pose2 explorerTruth(double f) { return {4.5 + 1.5 * f, 5.0, 0.0}; }
Pose2 explorerFused(double f) {
  const Pose2 t = explorerTruth(f);
  return {t.x, t.y + 0.4, t.theta};
}
Pose2 explorerOdometry(double f) {
  const Pose2 t = explorerTruth(f);
  return {t.x, t.y - 0.6 * f, t.theta};
}
Pose2 trackerExplorer(double f) {
  const Pose2 t = explorerTruth(f);
  return {t.x, t.y + 0.2, t.theta};
}

std::vector<int> beamsOnExplorer(double f) {
  const Eigen::Vector2d d = explorerTruth(f).translation() - baseEstimate().translation();
  const double bearing = std::atan2(d.y(), d.x());
  const int centre =
      static_cast<int>(std::lround((bearing + common::kPi) / (2.0 * common::kPi / kLaserBeams)));
  return {centre - 1, centre, centre + 1};
}

std::vector<cv::Point2d> planWaypoints() { return {{3, 6}, {4, 6}, {5, 6.5}, {3, 2}}; }

Pose2 capturePose() { return explorerFused(0.5); }

MetricBounds testBounds() {
  MetricBounds b;
  b.extend({0.0, 0.0});
  b.extend({10.0, 8.0});
  return b;
}

tether::truth_t makeTruth(int64_t utime, double f) {
  tether::truth_t m;
  m.utime = utime;
  m.num_robots = 2;
  m.names = {"base", "explorer"};
  m.poses = {common::toLcm(baseTruth()), common::toLcm(explorerTruth(f))};
  return m;
}

tether::pose_estimate_t makeExplorerPose(int64_t utime, double f) {
  tether::pose_estimate_t m{};
  m.utime = utime;
  m.pose = common::toLcm(explorerFused(f));
  common::covToArray(Eigen::Vector3d(0.04, 0.01, 0.01).asDiagonal().toDenseMatrix(), m.cov);
  m.odometry_pose = common::toLcm(explorerOdometry(f));
  m.sources = tether::pose_estimate_t::ODOMETRY | tether::pose_estimate_t::TRACKER;
  m.updates_accepted = 7;
  m.updates_rejected = 3;
  return m;
}

tether::tracker_t makeTracker(int64_t utime, double f) {
  tether::tracker_t m{};
  m.utime = utime;
  m.method = tether::tracker_t::LASER;
  m.valid = true;
  const Pose2 base = baseEstimate(), expl = trackerExplorer(f);
  const Eigen::Vector2d d = expl.translation() - base.translation();
  m.rho = d.norm();
  m.phi = std::atan2(d.y(), d.x()) - base.theta;
  m.theta = expl.theta - base.theta;
  common::covToArray(Eigen::Vector3d(1e-4, 1e-4, 1e-3).asDiagonal().toDenseMatrix(), m.cov_rpt);
  m.quality = 0.9;
  m.base_pose = common::toLcm(base);
  common::covToArray(Eigen::Vector3d(1e-3, 1e-3, 1e-4).asDiagonal().toDenseMatrix(), m.base_cov);
  m.explorer_pose = common::toLcm(expl);
  common::covToArray(Eigen::Vector3d(4e-3, 4e-3, 1e-3).asDiagonal().toDenseMatrix(),
                     m.explorer_cov);
  m.used_beams = beamsOnExplorer(f);
  m.num_used = static_cast<int32_t>(m.used_beams.size());
  return m;
}

tether::laser_scan_t makeScan(int64_t utime, double f) {
  tether::laser_scan_t m{};
  m.utime = utime;
  m.angle_min = static_cast<float>(-common::kPi);
  m.angle_increment = static_cast<float>(2.0 * common::kPi / kLaserBeams);
  m.range_min = 0.05f;
  m.range_max = 8.0f;
  m.num_ranges = kLaserBeams;
  m.ranges_mm.assign(kLaserBeams, common::rangeToMillimetres(static_cast<float>(kLaserRingRange)));
  const double dist = (explorerTruth(f).translation() - baseEstimate().translation()).norm();
  for (int i : beamsOnExplorer(f))
    m.ranges_mm[i] = common::rangeToMillimetres(static_cast<float>(dist - 0.1));
  m.ranges_mm[10] = 0;  // a beam with no return
  return m;
}

tether::plan_t makePlan(int64_t utime) {
  tether::plan_t m{};
  m.utime = utime;
  m.world = "synthetic";
  m.spacing = 1.0;
  m.num_legs = 1;
  m.base_stations = {common::toLcm(baseEstimate())};
  int id = 0;
  for (const auto& p : planWaypoints()) {
    tether::waypoint_t w{};
    w.id = id++;
    w.leg = 0;
    w.x = p.x;
    w.y = p.y;
    w.headings = {0.0, common::kPi / 2};
    w.num_headings = 2;
    m.waypoints.push_back(w);
  }
  m.num_waypoints = static_cast<int32_t>(m.waypoints.size());
  m.waypoints_done = kWaypointsDone;
  return m;
}

tether::capture_t makeCapture(int64_t utime) {
  tether::capture_t m{};
  m.utime = utime;
  m.capture_id = 0;
  m.leg = 0;
  m.waypoint_id = 1;
  m.heading_id = 0;
  cv::Mat img(24, 32, CV_8UC1, cv::Scalar(90));
  m.image = common::encodeImage(img, tether::image_t::PNG, utime);
  m.fused_pose = common::toLcm(capturePose());
  m.odometry_pose = common::toLcm(explorerOdometry(0.5));
  m.tracker_valid = true;
  m.tracker_pose = common::toLcm(trackerExplorer(0.5));
  return m;
}

void writeEvent(lcm::LogFile& log, const std::string& channel, int64_t timestamp,
                const std::vector<uint8_t>& data) {
  lcm::LogEvent ev;
  ev.eventnum = 0;
  ev.timestamp = timestamp;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(data.size());
  ev.data = const_cast<uint8_t*>(data.data());
  if (log.writeEvent(&ev) != 0) throw std::runtime_error("cannot write a log event on " + channel);
}

std::vector<Event> sessionEvents(const std::string& prefix) {
  std::vector<Event> events;
  for (int i = 0; i <= kSteps; ++i) {
    const int64_t t = kT0 + i * kStep;
    const double f = static_cast<double>(i) / kSteps;
    const int64_t stamp = 1'700'000'000'000'000 + i * kStep;  // wall-clock receive time
    if (i % 20 == 0) events.push_back({prefix + "PLAN", stamp, encode(makePlan(t))});
    events.push_back({prefix + "TRUTH", stamp, encode(makeTruth(t, f))});
    if (i % 2 == 0) {
      events.push_back({prefix + "BASE_LASER", stamp, encode(makeScan(t, f))});
      events.push_back({prefix + "TRACKER", stamp, encode(makeTracker(t, f))});
    }
    events.push_back({prefix + "EXPLORER_POSE", stamp, encode(makeExplorerPose(t, f))});
    if (i == kSteps / 2) events.push_back({prefix + "CAPTURE", stamp, encode(makeCapture(t))});
  }
  return events;
}

void writeLog(const std::string& path, const std::vector<Event>& events) {
  lcm::LogFile log(path, "w");
  if (!log.good()) throw std::runtime_error("cannot create log " + path);
  for (const auto& e : events) writeEvent(log, e.channel, e.timestamp, e.data);
}

void writeSessionLog(const std::string& path, const std::string& prefix) {
  writeLog(path, sessionEvents(prefix));
}

namespace {
bool colorIs(const cv::Mat& img, cv::Point p, const cv::Scalar& c, int tol) {
  return tol == 0 ? exactColor(img, p, c) : nearColor(img, p, c, 0, tol);
}
}  // namespace

void checkSessionFrame(const cv::Mat& frame, const MapTransform& t, int tol) {
  REQUIRE(frame.type() == CV_8UC3);
  const int r = std::max(4, static_cast<int>(std::lround(0.2 * t.scale())));  // body radius, px
  const int off = static_cast<int>(0.6 * r);
  const int line_tol = std::max(tol, 40);

  // The explorer's fused pose: a filled body centred on its pixel (the heading tick is east).
  const cv::Point e = t.toPoint(explorerFused(1.0).translation());
  CHECK(colorIs(frame, e, style::kExplorer, tol));
  CHECK(colorIs(frame, e + cv::Point(-off, 0), style::kExplorer, tol));
  CHECK(colorIs(frame, e + cv::Point(0, -off), style::kExplorer, tol));
  CHECK(colorIs(frame, e + cv::Point(0, off), style::kExplorer, tol));
  // Not mirrored: nothing of it where y would map without the flip.
  const cv::Point mirrored = t.toPoint({explorerFused(1.0).x, 8.0 - explorerFused(1.0).y});
  CHECK_FALSE(nearColor(frame, mirrored, style::kExplorer, 2, 40));

  // The base at the tracker's base pose.
  const cv::Point b = t.toPoint(baseEstimate().translation());
  CHECK(colorIs(frame, b, style::kBase, tol));
  CHECK(colorIs(frame, b + cv::Point(-off, 0), style::kBase, tol));
  CHECK(colorIs(frame, b + cv::Point(0, -off), style::kBase, tol));

  // Ground truth: an outlined body around the true pose, not filled.
  const cv::Point tr = t.toPoint(explorerTruth(1.0).translation());
  CHECK(nearColor(frame, tr + cv::Point(-r, 0), style::kTruth, 1, line_tol));
  CHECK_FALSE(nearColor(frame, tr + cv::Point(-r / 2, -r / 2), style::kTruth, 0, 40));

  // The odometry-only pose: a small ring.
  const cv::Point o = t.toPoint(explorerOdometry(1.0).translation());
  CHECK(nearColor(frame, o + cv::Point(-4, 0), style::kOdometry, 1, line_tol));

  // Laser points through the base pose; the used beams highlighted; no-return beams absent.
  const auto scan = makeScan(0, 1.0);
  auto beam = [&](int i) {
    const double a = scan.angle_min + i * static_cast<double>(scan.angle_increment);
    return t.toPoint(baseEstimate().transformPoint(
        {common::rangeFromMillimetres(scan.ranges_mm[i]) * std::cos(a),
         common::rangeFromMillimetres(scan.ranges_mm[i]) * std::sin(a)}));
  };
  CHECK(colorIs(frame, beam(0), style::kLaser, tol));
  CHECK(colorIs(frame, beam(90), style::kLaser, tol));
  const cv::Point no_return = t.toPoint(baseEstimate().transformPoint(
      {kLaserRingRange * std::cos(scan.angle_min + 10 * scan.angle_increment),
       kLaserRingRange * std::sin(scan.angle_min + 10 * scan.angle_increment)}));
  if (tol == 0) CHECK_FALSE(exactColor(frame, no_return, style::kLaser));
  const int used = beamsOnExplorer(1.0)[1];
  CHECK(colorIs(frame, beam(used), style::kLaserUsed, tol));

  // Waypoints: done ones filled, the current one ringed, pending ones outlined.
  const auto wps = planWaypoints();
  CHECK(colorIs(frame, t.toPoint(wps[0].x, wps[0].y), style::kWaypointDone, tol));
  CHECK(colorIs(frame, t.toPoint(wps[1].x, wps[1].y), style::kWaypointDone, tol));
  CHECK(nearColor(frame, t.toPoint(wps[2].x, wps[2].y) + cv::Point(-7, 0), style::kWaypointCurrent,
                  1, line_tol));
  CHECK(nearColor(frame, t.toPoint(wps[3].x, wps[3].y) + cv::Point(-4, 0), style::kWaypointPending,
                  1, line_tol));
  CHECK_FALSE(nearColor(frame, t.toPoint(wps[3].x, wps[3].y), style::kWaypointDone, 1, 40));

  // The tracker's ray from the base to its explorer fix.
  const Eigen::Vector2d mid =
      0.5 * (baseEstimate().translation() + trackerExplorer(1.0).translation());
  CHECK(nearColor(frame, t.toPoint(mid), style::kTrackerRay, 1, line_tol));

  // The capture marker at its fused pose.
  CHECK(colorIs(frame, t.toPoint(capturePose().translation()), style::kCapture, tol));
}

std::vector<uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string freshTempDir(const std::string& tag) {
  const fs::path dir =
      fs::temp_directory_path() / ("tether_viewer_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

bool exactColor(const cv::Mat& bgr, cv::Point p, const cv::Scalar& color) {
  if (p.x < 0 || p.y < 0 || p.x >= bgr.cols || p.y >= bgr.rows) return false;
  const cv::Vec3b v = bgr.at<cv::Vec3b>(p);
  return v[0] == color[0] && v[1] == color[1] && v[2] == color[2];
}

bool nearColor(const cv::Mat& bgr, cv::Point p, const cv::Scalar& color, int radius, int tol) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const cv::Point q = p + cv::Point(dx, dy);
      if (q.x < 0 || q.y < 0 || q.x >= bgr.cols || q.y >= bgr.rows) continue;
      const cv::Vec3b v = bgr.at<cv::Vec3b>(q);
      if (std::abs(v[0] - color[0]) <= tol && std::abs(v[1] - color[1]) <= tol &&
          std::abs(v[2] - color[2]) <= tol) {
        return true;
      }
    }
  }
  return false;
}

int runCommand(const std::string& command, std::string* output) {
  const std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  std::string out;
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = ::pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string tetherViewPath() { return std::string(TETHER_BINARY_DIR) + "/bin/tether-view"; }

}  // namespace tether::viewer::testing
