#pragma once
// `tether-log check`: what is wrong with a log. Events on tether channels that do not decode as
// their channel's type (or do, but fail the subscribers' checks), event time stamps that go
// back, damaged stretches the reader stepped over, and, given the session directory the log
// belongs to, the captures of its capture index (explorer_robot/capture_store.h) with no CAPTURE
// event in the log (what session/capture_log_repair.h appends after a session).

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "logtool/log_progress.h"

namespace tether::logtool {

struct LogCheckOptions {
  std::string session_dir;  // empty: no capture check
  std::string prefix;       // of the session's channel names
  // A logger's threads stamp events a few microseconds out of order; only a larger step back (a
  // clock set back, logs joined) is a problem.
  double time_tolerance_s = 0.01;
};

struct LogCheck {
  int64_t events = 0;
  std::map<std::string, int64_t> undecodable;  // channel -> events
  std::map<std::string, int64_t> invalid;      // channel -> events that decode but fail checks
  std::map<std::string, int64_t> foreign;      // channels that are not tether's -> events
  int64_t time_back = 0;    // events stamped more than the tolerance before the latest one
  int64_t time_jitter = 0;  // events stamped before the latest one, within the tolerance
  int64_t first_time_back_event = -1;  // index in the file of the first of them
  int64_t largest_step_back_us = 0;
  int64_t damaged_regions = 0;
  std::string last_damage;
  // With a session directory:
  bool captures_checked = false;
  int captures_indexed = 0, captures_in_log = 0, duplicate_capture_events = 0;
  std::vector<int64_t> missing_capture_ids;    // in the index, not in the log; ascending
  std::vector<int64_t> unindexed_capture_ids;  // in the log, not in the index; ascending

  // No problem found. Foreign channels are none (other programs may share a bus), nor are
  // repeated CAPTURE events (a resumed explorer may send a capture again).
  bool ok() const;
};

// Throws std::runtime_error naming the file when the log, or the session's capture index, cannot
// be read.
LogCheck checkLog(const std::string& path, const LogCheckOptions& options,
                  const ProgressFn& progress = {});

nlohmann::json checkJson(const LogCheck& c);
std::string checkText(const LogCheck& c);

}  // namespace tether::logtool
