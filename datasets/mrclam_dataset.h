#pragma once
// Reader of the UTIAS Multi-Robot Cooperative Localization and Mapping (MRCLAM) dataset format
// (Leung, Barfoot, Liu, IJRR 2011). A dataset directory holds, each with '#' header lines and
// whitespace-separated columns:
//   Barcodes.dat               subject, barcode (subjects 1..N are the robots, then landmarks)
//   Landmark_Groundtruth.dat   subject, x, y, std-dev x, std-dev y
//   RobotN_Odometry.dat        time [s], forward velocity [m/s], angular velocity [rad/s]
//   RobotN_Measurement.dat     time [s], barcode, range [m], bearing [rad]
//   RobotN_Groundtruth.dat     time [s], x [m], y [m], heading [rad]
// The robots are found as Robot1.., RobotN with all three files present (N >= 1). Measurements
// whose barcode is in no table are misreads: dropped and counted. Every missing file or
// malformed line throws MrclamError naming the file and the line.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/pose2.h"

namespace tether::datasets {

class MrclamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MrclamOdometry {
  int64_t utime;  // us (dataset clock: seconds since the epoch x 1e6)
  double v;       // m/s
  double omega;   // rad/s
};

struct MrclamMeasurement {
  int64_t utime;
  int barcode;
  int subject;     // through Barcodes.dat
  double range;    // m
  double bearing;  // rad, from the observer's heading, counter-clockwise
};

struct TimedPose {
  int64_t utime;
  common::Pose2 pose;
};

struct MrclamLandmark {
  int subject;
  Eigen::Vector2d position;  // m
  Eigen::Vector2d stddev;    // m, of x and y
};

struct MrclamRobot {
  int subject = 0;   // 1..N
  std::string name;  // "Robot1"
  std::vector<MrclamOdometry> odometry;
  std::vector<MrclamMeasurement> measurements;  // misreads removed
  std::vector<TimedPose> groundtruth;
  int64_t misreads = 0;  // measurement rows with an unknown barcode
};

struct MrclamDataset {
  std::string directory;
  std::vector<MrclamRobot> robots;          // robots[i].subject == i + 1
  std::map<int, MrclamLandmark> landmarks;  // by subject
  std::map<int, int> barcode_to_subject;
  int64_t start_utime = 0;  // earliest time kept in any file
  int64_t end_utime = 0;    // latest time kept in any file

  int numRobots() const { return static_cast<int>(robots.size()); }
  bool isRobot(int subject) const { return subject >= 1 && subject <= numRobots(); }
  int64_t misreads() const;
  size_t numMeasurements() const;
};

struct MrclamLoadOptions {
  // Keep only rows with time in [t0 + start_offset_s, t0 + start_offset_s + duration_s], t0 the
  // earliest time in the dataset; duration_s <= 0 keeps everything from the start offset on.
  double start_offset_s = 0.0;
  double duration_s = 0.0;
};

MrclamDataset loadMrclam(const std::string& directory, const MrclamLoadOptions& options = {});

// Ground-truth pose at utime, linearly interpolated (heading along the shorter arc); nullopt
// outside the track or across a gap longer than max_gap_us (motion-capture dropouts).
std::optional<common::Pose2> interpolateTrack(const std::vector<TimedPose>& track, int64_t utime,
                                              int64_t max_gap_us = 200000);

// Dead reckoning of (v, omega) commands: each sample holds until the next one (exact arcs).
// Returns one pose per sample, the first equal to `start`, in the frame of `start`.
std::vector<TimedPose> integrateOdometry(const std::vector<MrclamOdometry>& odometry,
                                         const common::Pose2& start);

}  // namespace tether::datasets
