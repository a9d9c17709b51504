#pragma once
// What `tether-log info` tells of a log, like `rosbag info`: its span, and for each channel the
// events, the bytes they take in the file, their rate and the message types they carry (by
// fingerprint). One pass; only the first eight bytes of a message are looked at.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "logtool/log_progress.h"

namespace tether::logtool {

struct ChannelSummary {
  std::string name;
  int64_t events = 0;
  int64_t bytes = 0;                        // in the file: event header, channel name and message
  int64_t first_utime = 0, last_utime = 0;  // event time stamps (the logger's clock), us
  std::map<std::string, int64_t> types;     // type name (message_fingerprints.h) -> events
  // Events a second between the first and the last of the channel's events; 0 for one event.
  double rateHz() const;
};

struct LogSummary {
  std::string path;
  long file_bytes = 0;
  int64_t events = 0;
  int64_t first_utime = 0, last_utime = 0;  // event time stamps, us
  int64_t damaged_regions = 0;              // stretches the reader stepped over
  std::vector<ChannelSummary> channels;     // by name
  double durationS() const { return 1e-6 * static_cast<double>(last_utime - first_utime); }
};

// Reads the log through common::LcmLogReader. Throws std::runtime_error naming the file when it
// cannot be read.
LogSummary summarizeLog(const std::string& path, const ProgressFn& progress = {});

nlohmann::json summaryJson(const LogSummary& s);
// The table a person reads.
std::string summaryText(const LogSummary& s);

}  // namespace tether::logtool
