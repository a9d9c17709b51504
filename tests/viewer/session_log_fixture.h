#pragma once
// A small synthetic session with known poses, as decoded messages and as an LCM log file,
// for the viewer tests. Message time runs from kT0 for kDuration in steps of kStep.

#include <cstdint>
#include <lcm/lcm-cpp.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "common/pose2.h"
#include "tether/capture_t.hpp"
#include "tether/laser_scan_t.hpp"
#include "tether/plan_t.hpp"
#include "tether/pose_estimate_t.hpp"
#include "tether/tracker_t.hpp"
#include "tether/truth_t.hpp"
#include "viewer/map_transform.h"

namespace tether::viewer::testing {

constexpr int64_t kT0 = 1'000'000'000;  // us
constexpr int64_t kStep = 50'000;       // us between TRUTH / EXPLORER_POSE messages
constexpr int kSteps = 40;              // the last message is at kT0 + kSteps * kStep (2 s)
constexpr int kLaserBeams = 360;
constexpr double kLaserRingRange = 1.5;  // m, every beam not on the explorer

// Poses at fraction f in [0, 1] of the session.
common::Pose2 baseEstimate();              // (2, 4, 0), from TRACKER
common::Pose2 baseTruth();                 // (2, 3.7, 0)
common::Pose2 explorerTruth(double f);     // (4.5 + 1.5 f, 5, 0)
common::Pose2 explorerFused(double f);     // truth + (0, 0.4)
common::Pose2 explorerOdometry(double f);  // truth + (0, -0.6 f)
common::Pose2 trackerExplorer(double f);   // truth + (0, 0.2)
// Beams of the scan at f that hit the explorer (and that the tracker reports as used).
std::vector<int> beamsOnExplorer(double f);
// Plan waypoints (x, y); waypoints_done = 2.
std::vector<cv::Point2d> planWaypoints();
constexpr int kWaypointsDone = 2;
// The capture at t = 1 s, at the fused pose then.
common::Pose2 capturePose();

// The fixed view the tests draw with (--bounds 0,0,10,8).
MetricBounds testBounds();
constexpr const char* kTestBoundsArg = "0,0,10,8";

tether::truth_t makeTruth(int64_t utime, double f);
tether::pose_estimate_t makeExplorerPose(int64_t utime, double f);
tether::tracker_t makeTracker(int64_t utime, double f);
tether::laser_scan_t makeScan(int64_t utime, double f);
tether::plan_t makePlan(int64_t utime);
tether::capture_t makeCapture(int64_t utime);

template <typename Msg>
std::vector<uint8_t> encode(const Msg& m) {
  std::vector<uint8_t> buf(m.getEncodedSize());
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

struct Event {
  std::string channel;
  int64_t timestamp;  // us, log (receive) time
  std::vector<uint8_t> data;
};
// The session: PLAN first and every second, TRUTH and EXPLORER_POSE every kStep, BASE_LASER and
// TRACKER (same utime) every 2 kStep, one CAPTURE at 1 s. Channel names get `prefix`.
std::vector<Event> sessionEvents(const std::string& prefix = "");
// Frames a viewer at `fps` draws from the session (one per period, the last at its end).
constexpr int expectedFrames(int fps) {
  return static_cast<int>(kSteps * kStep * fps / 1'000'000) + 1;
}

void writeEvent(lcm::LogFile& log, const std::string& channel, int64_t timestamp,
                const std::vector<uint8_t>& data);

// Writes events as a log file; throws std::runtime_error if it cannot.
void writeLog(const std::string& path, const std::vector<Event>& events);
void writeSessionLog(const std::string& path, const std::string& prefix = "");

// Checks (with Catch) that a frame shows the session's end state where `t` maps it: robots,
// truth, laser points and used beams, waypoints, tracker ray, capture. `tol` allows for
// lossy video.
void checkSessionFrame(const cv::Mat& frame, const MapTransform& t, int tol = 0);

// Bytes of a file, and writing them.
std::vector<uint8_t> readBytes(const std::string& path);
void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes);

// A fresh empty directory under the system temp dir, named after `tag` and the process id.
std::string freshTempDir(const std::string& tag);

// True when some pixel within `radius` of p has every channel within `tol` of color.
bool nearColor(const cv::Mat& bgr, cv::Point p, const cv::Scalar& color, int radius = 1,
               int tol = 40);
bool exactColor(const cv::Mat& bgr, cv::Point p, const cv::Scalar& color);

// Runs a command through the shell with stdout+stderr captured; returns the exit status.
int runCommand(const std::string& command, std::string* output);
std::string tetherViewPath();

}  // namespace tether::viewer::testing
