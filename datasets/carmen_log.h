#pragma once
// Reader of CARMEN log files (Radish datasets, ../shared/data/carmen/*.log.gz): the FLASER
// lines, i.e. front-laser scans, as ranges with their beam angles.
//
// Line format: FLASER n r1 .. rn x y theta odom_x odom_y odom_theta timestamp host logger_ts.
// The old FLASER message carries no angles: the scanner covers 180° from -90° (right) to +90°
// (left). With an odd n (361) the beams include both ends (resolution 180°/(n-1)); with an even
// n (180, 360) they are 180°/n apart from -90°. Gzipped files are read through `gzip -dc`.

#include <string>
#include <vector>

#include "common/pose2.h"

namespace tether::datasets {

struct CarmenScan {
  std::vector<float> ranges;     // m, as logged (the scanner's maximum, e.g. 50 or 81.9, = nothing)
  double angle_min = 0.0;        // rad, beam 0, sensor frame (CCW, 0 forward)
  double angle_increment = 0.0;  // rad
  common::Pose2 laser_pose;      // world, as logged (SLAM-corrected in the "-corrected" logs)
  common::Pose2 odom_pose;
  double timestamp = 0.0;  // s
  int line = 0;            // 1-based line number in the file
};

struct CarmenLog {
  std::string path;
  std::vector<CarmenScan> scans;
  int lines = 0;
  int other_lines = 0;  // lines of other message types (ODOM, PARAM, comments ...)
};

// Parses one FLASER line. Throws std::runtime_error naming `source`, the line number and the
// field when the line is malformed (too few fields, a non-number, a negative beam count).
CarmenScan parseFlaserLine(const std::string& line, const std::string& source, int line_no);

// Reads every FLASER scan of a log (plain text, or .gz). Throws std::runtime_error naming the
// file when it cannot be opened, or when a FLASER line is malformed.
CarmenLog readCarmenLog(const std::string& path);

// The maximum plausible range: readings at or above it mean "no return" (CARMEN logs use the
// scanner's maximum, 50 m or more, for that).
constexpr double kCarmenNoReturn = 49.9;

}  // namespace tether::datasets
