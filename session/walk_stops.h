#pragma once
// The stops of a single-robot walk as tether-explorer --single-robot wrote them
// (OUT/localization_walk.csv, explorer_robot/localization_walk.h): read back by column name, so
// that a column added to the file does not break the report. The file, not the log, is what
// reports use: a line is written whole and synced, while a UDP message can be lost.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/pose2.h"

namespace tether::session {

struct WalkStopRow {
  int step = 0;
  int64_t utime = 0;         // us, time of `fused` and `odometry`
  int64_t image_utime = -1;  // us, -1: no image
  bool reached = true;       // false: the step was given up (blocked)
  common::Pose2 fused, odometry;
  std::optional<common::Pose2> fix;  // the localizer's estimate, when one came
  std::string outcome;  // used, gated, rejected_by_localizer, timed_out, no_image, invalid
  int views = 1;        // viewing directions looked in (files without the column: 1)
};

// The file's name in a session directory.
constexpr const char* kWalkStopsFile = "localization_walk.csv";

// Throws std::runtime_error naming the file, the line and the column when the file cannot be
// read, lacks a column the report needs or holds a value that is not a number.
std::vector<WalkStopRow> readWalkStops(const std::string& csv_path);

}  // namespace tether::session
